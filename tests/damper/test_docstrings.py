"""Every public function of the damper equation modules documents each argument with a [unit]."""

from __future__ import annotations

import importlib
import inspect
import re

import pytest

MODULES = ("oil", "geometry", "leakage", "orifices", "valve", "model", "chambers", "solvers", "reference_ivp",
           "linear", "plausibility", "design")
# simulate.py: only these two are in scope; simulate() is documented as well and checked too
SIMULATE = ("simulate", "map_chunks", "force_velocity_characteristic")
UNIT = re.compile(r"\[[^\]]+\]")


def _public_functions():
    for name in MODULES:
        mod = importlib.import_module(f"workbench.damper.{name}")
        for fname, obj in vars(mod).items():
            fn = getattr(obj, "py_func", obj)  # numba dispatchers keep the Python function
            if not fname.startswith("_") and inspect.isfunction(fn) and fn.__module__ == mod.__name__:
                yield pytest.param(fn, id=f"{name}.{fname}")
    mod = importlib.import_module("workbench.damper.simulate")
    for fname in SIMULATE:
        yield pytest.param(getattr(mod, fname), id=f"simulate.{fname}")


def _parameter_blocks(doc: str) -> dict[str, str]:
    """Entries of the numpydoc ``Parameters`` section: name -> header line plus its indented description."""
    lines = inspect.cleandoc(doc).splitlines()
    try:
        start = next(i for i, line in enumerate(lines[:-1]) if line.strip() == "Parameters"
                     and set(lines[i + 1].strip()) == {"-"})
    except StopIteration:
        return {}
    blocks: dict[str, str] = {}
    current = None
    for line in lines[start + 2:]:
        if line.strip() and not line.startswith(" "):
            if re.fullmatch(r"-+", line.strip()) or line.strip() in ("Returns", "Notes", "Raises", "Yields",
                                                                    "References", "See Also", "Examples"):
                break
            header = line.split(" : ")[0]
            current = [n.strip().lstrip("*") for n in header.split(",")]
            for n in current:
                blocks[n] = line
        elif current:
            for n in current:
                blocks[n] += "\n" + line
    return blocks


@pytest.mark.parametrize("fn", list(_public_functions()))
def test_every_argument_has_a_unit(fn):
    doc = fn.__doc__ or ""
    blocks = _parameter_blocks(doc)
    args = [p.name for p in inspect.signature(fn).parameters.values()
            if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]
    assert blocks or not args, f"{fn.__qualname__}: no numpydoc Parameters section"
    missing = [a for a in args if a not in blocks]
    assert not missing, f"{fn.__qualname__}: arguments not in Parameters: {missing}"
    unitless = [a for a in args if not UNIT.search(blocks[a])]
    assert not unitless, f"{fn.__qualname__}: arguments without a [unit]: {unitless}"
    assert re.search(r"^Returns\n-+$", inspect.cleandoc(doc), re.M), f"{fn.__qualname__}: no Returns section"


def test_parser_sees_a_missing_unit():
    """The check can fail: an entry without brackets is reported."""
    doc = "X.\n\nParameters\n----------\nP : array_like\n    pressure\nT : float\n    temperature [degC]\n"
    blocks = _parameter_blocks(doc)
    assert set(blocks) == {"P", "T"}
    assert not UNIT.search(blocks["P"]) and UNIT.search(blocks["T"])
