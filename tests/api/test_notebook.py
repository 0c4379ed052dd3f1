"""The shipped notebook (examples/workbench_api.ipynb) runs from top to bottom without an error,
executed by a Jupyter kernel as a user would run it (nbclient and ipykernel: the test extras of the
README's install), and writes its reports into the folder ``WORKBENCH_NOTEBOOK_OUT`` names (else a
temporary one), never beside itself: opened from examples/, it would write into the repository."""

from __future__ import annotations

import shutil
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOK = ROOT / "examples" / "workbench_api.ipynb"


def test_notebook_uses_only_the_installed_packages():
    # every module the notebook imports is the package's or one of its declared dependencies (or the
    # standard library): nothing a user must install besides `pip install -e ".[test]"`
    import json
    import re
    import sys
    import tomllib

    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    declared = {re.split(r"[<>=\[ ;]", d)[0].lower().replace("-", "_")
                for d in meta["dependencies"] + meta["optional-dependencies"]["test"]}
    code = "\n".join("".join(c["source"]) for c in json.loads(NOTEBOOK.read_text())["cells"]
                     if c["cell_type"] == "code")
    imported = {m.split(".")[0] for m in re.findall(r"^\s*(?:from|import)\s+([\w.]+)", code, flags=re.MULTILINE)}
    foreign = {m for m in imported
               if m not in sys.stdlib_module_names and m != "workbench" and m.lower() not in declared}
    assert not foreign, f"the notebook imports {sorted(foreign)}, which the install does not provide"
    assert 'Path("notebook_output")' not in code  # a folder relative to where it is opened


def test_notebook_runs_without_error(tmp_path, monkeypatch):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    opened_in = tmp_path / "examples"  # where the user opens it: nothing may be written here
    opened_in.mkdir()
    shutil.copy(NOTEBOOK, opened_in / NOTEBOOK.name)
    out = tmp_path / "named"
    monkeypatch.setenv("WORKBENCH_NOTEBOOK_OUT", str(out))  # the kernel inherits it
    nb = nbformat.read(opened_in / NOTEBOOK.name, as_version=4)
    client = nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                                     resources={"metadata": {"path": str(opened_in)}})
    start = time.perf_counter()
    client.execute()  # raises CellExecutionError on the first cell that fails
    print(f"notebook executed in {time.perf_counter() - start:.1f} s")
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    html = [o["data"]["text/html"] for o in outputs if "text/html" in o.get("data", {})]
    assert any("Verdict." in h and "loop_figures" in h for h in html)  # the Result's Jupyter view
    # figures are drawn: the report's Figure shown from res.figures, and the notebook's own plot
    assert sum(bool(o.get("data", {}).get("image/png")) for o in outputs) >= 2
    # the reports went to the named folder, with the proposals' design files; none beside the notebook
    assert sorted(p.name for p in opened_in.iterdir()) == [NOTEBOOK.name]
    assert (out / "d0_07" / "report.html").is_file() and (out / "small_sobol" / "sobol_indices.csv").is_file()
    assert (out / "tiny_redesign" / "designs" / "P1.yaml").is_file()
