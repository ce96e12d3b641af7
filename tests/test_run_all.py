"""Run All, as Jupyter does it (a real kernel, every cell in order, the rehearsal cells included), on the procedure
notebooks that the browser test does not open (03, 04, 04e), on a machine without hardware: it completes, each `#| hardware`
cell says in one line that it was skipped, and each rehearsal cell shows its panel."""

import os, shutil

import pytest

from browser import ROOT
from whole_notebooks import PROCEDURES, RUN_ALL, notebook  # run whole here only: nbdev-test leaves them to this test

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

WIDGET = "application/vnd.jupyter.widget-view+json"


def flags(cell) -> set:
    return {l.strip()[3:].strip() for l in cell.source.splitlines()[:3] if l.strip().startswith("#|")}


# 03 sweeps the emulated hand on the wall clock behind the SDK's reply timeout: alone (a hand reply was lost beside a
# training on the other core)
ALONE = pytest.mark.realtime
@pytest.mark.parametrize("name", [pytest.param(n, marks=ALONE) if n.startswith("03_") else n for n in RUN_ALL])
def test_run_all_without_hardware(name, tmp_path, monkeypatch):
    monkeypatch.delenv("GIFT_HARDWARE", raising=False)
    monkeypatch.setenv("HF_HUB_OFFLINE", "1")
    monkeypatch.delenv("MPLBACKEND", raising=False)
    shutil.copy(notebook(name), tmp_path / name)
    nb = nbformat.read(tmp_path / name, as_version=4)
    client = nbclient.NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    )
    client.execute()  # raises CellExecutionError on any error
    cells = [c for c in nb.cells if c.cell_type == "code"]
    for c in cells:
        text = "".join(o.get("text", "") for o in c.outputs if o.output_type == "stream")
        if "hardware" in flags(c):
            assert text.startswith("skipped: this cell needs the lab's hardware"), text
        if "rehearsal" in flags(c):
            assert any(WIDGET in o.get("data", {}) for o in c.outputs), f"{name}: a rehearsal cell showed no panel"
    if name in PROCEDURES: assert any("rehearsal" in flags(c) for c in cells), f"{name} has no rehearsal cell"
