"""The model fingerprint: a hash of what determines a result, so that a cached or resumed result is
never served by another model.

It covers the source of every module that computes a result (the physics packages, the kernels,
the outputs, the unit handling and the excitations) and the versions of the numerical libraries
the kernels run on. A change to a law (an orifice area, a valve equation) changes it; a change to a
report's wording does not.
"""

from __future__ import annotations

import functools
import hashlib
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent
#: the parts of the package that compute results (relative to the package folder)
MODEL_SOURCES = ("damper", "shim", "pantograph", "catenary", "evaluation", "sensitivity", "identification",
                 "excitation.py", "units.py")
#: libraries whose version can change a result
LIBRARIES = ("numpy", "scipy", "numba")


def _library_versions() -> list[str]:
    from importlib import metadata

    out = []
    for name in LIBRARIES:
        try:
            out.append(f"{name}=={metadata.version(name)}")
        except metadata.PackageNotFoundError:
            out.append(f"{name} absent")
    return out


def source_files(root: Path = PACKAGE, parts=MODEL_SOURCES) -> list[Path]:
    """The model's source files under ``root``, sorted (``.py`` files and the parameter files)."""
    files: list[Path] = []
    for part in parts:
        p = root / part
        if p.is_file():
            files.append(p)
        elif p.is_dir():
            files += [f for f in p.rglob("*") if f.is_file() and f.suffix in (".py", ".yaml", ".csv")
                      and "__pycache__" not in f.parts]
    return sorted(files)


def compute_fingerprint(root: Path = PACKAGE, parts=MODEL_SOURCES) -> str:
    """sha256 (hex) of the model's sources under ``root`` and the numerical libraries' versions."""
    h = hashlib.sha256()
    for f in source_files(root, parts):
        h.update(str(f.relative_to(root)).encode())
        h.update(b"\0")
        h.update(f.read_bytes())
        h.update(b"\0")
    for v in _library_versions():
        h.update(v.encode())
    return h.hexdigest()


@functools.lru_cache(maxsize=1)
def model_fingerprint() -> str:
    """The fingerprint of the installed model (computed once per process)."""
    return compute_fingerprint()


def fingerprint_words() -> str:
    """One line for a report's sources: the fingerprint and what it covers."""
    return (f"Model fingerprint `{model_fingerprint()[:16]}` (sha256 of the sources of "
            f"{', '.join(MODEL_SOURCES)} and of {', '.join(_library_versions())}): a cached or resumed result "
            "of another fingerprint is never used.")
