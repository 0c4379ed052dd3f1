"""The shipped notebook (examples/workbench_api.ipynb) runs from top to bottom without an error,
executed by a Jupyter kernel as a user would run it (nbclient), in a scratch folder."""

from __future__ import annotations

import shutil
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOK = ROOT / "examples" / "workbench_api.ipynb"


def test_notebook_runs_without_error(tmp_path):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    shutil.copy(NOTEBOOK, tmp_path / NOTEBOOK.name)
    nb = nbformat.read(tmp_path / NOTEBOOK.name, as_version=4)
    client = nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    start = time.perf_counter()
    client.execute()  # raises CellExecutionError on the first cell that fails
    print(f"notebook executed in {time.perf_counter() - start:.1f} s")
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    html = [o["data"]["text/html"] for o in outputs if "text/html" in o.get("data", {})]
    assert any("Verdict." in h and "loop_figures" in h for h in html)  # the Result's Jupyter view
    # figures are drawn: the report's Figure shown from res.figures, and the notebook's own plot
    assert sum(bool(o.get("data", {}).get("image/png")) for o in outputs) >= 2
    # the reports went to the notebook's own folder, with the proposals' design files
    out = tmp_path / "notebook_output"
    assert (out / "d0_07" / "report.html").is_file() and (out / "small_sobol" / "sobol_indices.csv").is_file()
    assert (out / "tiny_redesign" / "designs" / "P1.yaml").is_file()
