"""Executed notebooks read as a book: every live view and every picture carries a still.

Each master runs here top to bottom once, by nbmake's rule (nbclient, 300 s a cell, an
error fails the run unless its cell is tagged ``raises-exception``); this is the masters'
run in CI (``.ci/test`` gives nbmake only the student copies). A live view's saved
output is a widget; on GitHub, nbviewer, an exported HTML page or a
JupyterLab without widget state there is no kernel to draw it. Each notebook is executed
here with nbclient, as a student's Run All would, and every widget output must carry an
image beside the widget view; one executed notebook is rendered to HTML by nbconvert and
its pictures must be in the page.
"""

from __future__ import annotations

import base64
import io
from pathlib import Path

import nbformat
import numpy as np
import pytest
from PIL import Image

from labkit.lectures import NOTEBOOKS as LECTURE_NOTEBOOKS

ROOT = Path(__file__).resolve().parents[2]
# labkit/lectures.py is the one list: a notebook missing from notebooks/ fails its tests.
NOTEBOOKS = sorted(ROOT / "notebooks" / f"{name}.ipynb" for name in LECTURE_NOTEBOOKS.values())
WIDGET = "application/vnd.jupyter.widget-view+json"
STILLS = ("image/png", "image/jpeg")

pytestmark = [pytest.mark.notebook, pytest.mark.render, pytest.mark.slow]

_executed: dict[Path, nbformat.NotebookNode] = {}


def _execute(path: Path) -> nbformat.NotebookNode:
    if path not in _executed:
        from nbclient import NotebookClient

        nb = nbformat.read(path, as_version=4)
        # cells tagged raises-exception may fail; any other error fails the test
        NotebookClient(nb, timeout=300, kernel_name="python3",
                       resources={"metadata": {"path": str(path.parent)}}).execute()
        _executed[path] = nb
    return _executed[path]


def _outputs(nb: nbformat.NotebookNode):
    for index, cell in enumerate(nb.cells):
        for output in cell.get("outputs", []):
            if output.output_type in ("display_data", "execute_result"):
                yield index, output.data


def _image(data: dict) -> np.ndarray:
    mime = next(m for m in STILLS if m in data)
    return np.asarray(Image.open(io.BytesIO(base64.b64decode(data[mime]))).convert("RGB"))


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_master_runs_top_to_bottom(path: Path) -> None:
    nb = _execute(path)  # raises CellExecutionError at an error outside raises-exception
    unrun = [i for i, c in enumerate(nb.cells)
             if c.cell_type == "code" and c.source.strip() and c.execution_count is None]
    assert not unrun, f"{path.name}: cells {unrun} did not run"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_every_widget_output_carries_an_image(path: Path) -> None:
    nb = _execute(path)
    widgets = 0
    for index, data in _outputs(nb):
        text = data.get("text/plain", "")
        if WIDGET in data:
            widgets += 1
            assert any(m in data for m in STILLS), (
                f"{path.name}, cell {index}: a widget output without a still image")
            still = _image(data)
            assert min(still.shape[:2]) >= 16 and still.max() != still.min(), (
                f"{path.name}, cell {index}: the still is blank or tiny ({still.shape})")
        assert not text.startswith(("VBox(", "HBox(", "Image(")), (
            f"{path.name}, cell {index}: an output reads {text[:40]!r} without a kernel")
        if any(m in data for m in STILLS):
            _image(data)  # decodes
    if path.name != "00_getting_started.ipynb":
        assert widgets, f"{path.name} shows no live view"


def test_an_exported_page_shows_the_pictures_and_the_live_views() -> None:
    from nbconvert import HTMLExporter

    nb = _execute(ROOT / "notebooks" / "05_fractals.ipynb")
    stills = [data for _, data in _outputs(nb) if any(m in data for m in STILLS)]
    assert sum(WIDGET in d for d in stills) >= 3 and sum(WIDGET not in d for d in stills) >= 3
    # as GitHub, nbviewer or a JupyterLab without saved widget state see it
    page = nbformat.from_dict(nb)
    page.metadata.pop("widgets", None)
    html, _ = HTMLExporter().from_notebook_node(page)
    for data in stills:
        mime = next(m for m in STILLS if m in data)
        assert f"data:{mime};base64,{data[mime]}" in html.replace("\n", ""), (
            "an image output is missing from the page")
    assert "VBox(" not in html
