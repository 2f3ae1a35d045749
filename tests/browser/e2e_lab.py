"""One notebook open in JupyterLab (or Notebook 7), driven through the page and its own
commands.

The server runs with ``expose_app_in_browser``, so the page's ``window.jupyterapp`` runs
commands (``notebook:run-all-below``) and reads the notebook model (sources, execution
counts, outputs, nbgrader metadata) the way the UI itself does.
"""

from __future__ import annotations

import json
import time
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # only for the hints: this module imports on its own
    from e2e_servers import Server

__all__ = ["LabPage"]

_NOTEBOOK_JS = """() => {
  const app = window.jupyterapp;
  const w = app && app.shell.currentWidget;
  return w && w.content && w.sessionContext ? w : null;
}"""

_CELLS_JS = """() => {
  const w = window.jupyterapp.shell.currentWidget;
  return w.content.widgets.map((cell, index) => {
    const m = cell.model;
    const outputs = m.type === 'code' ? m.outputs.toJSON() : [];
    return {index, type: m.type, source: m.sharedModel.getSource(),
            count: m.type === 'code' ? m.executionCount : null,
            tags: m.getMetadata('tags') || [], nbgrader: m.getMetadata('nbgrader') || {},
            errors: outputs.filter(o => o.output_type === 'error')
                           .map(o => o.ename + ': ' + o.evalue)};
  });
}"""


class LabPage:
    """One notebook open in JupyterLab, driven through the page and JupyterLab's commands."""

    def __init__(self, page: Any, server: Server, path: str) -> None:
        self.page = page
        self.server = server
        self.path = path

    def open(self, timeout: float = 120.0) -> float:
        """Open the notebook and wait until its kernel is idle; returns the seconds taken."""
        start = time.perf_counter()
        # JupyterLab, or Notebook 7 (a server from e2e_servers.jupyter_notebook)
        url = (self.server.url(f"/notebooks/{self.path}")
               if self.server.extra.get("app") == "notebook"
               else self.server.url(f"/lab/tree/{self.path}") + "&reset")
        self.page.goto(url, timeout=timeout * 1000)
        self.page.wait_for_function(
            f"""() => {{ const w = ({_NOTEBOOK_JS})();
                 return w && w.context.path === {json.dumps(self.path)} && w.context.isReady
                   && w.sessionContext.session && w.sessionContext.session.kernel
                   && w.sessionContext.session.kernel.status === 'idle'; }}""",
            timeout=timeout * 1000, polling=200)
        return time.perf_counter() - start

    def cells(self) -> list[dict]:
        return self.page.evaluate(_CELLS_JS)

    def _kernel_idle(self) -> bool:
        return self.page.evaluate(
            "() => window.jupyterapp.shell.currentWidget.sessionContext.session.kernel.status"
            " === 'idle'")

    def _run(self, command: str, index: int, timeout: float) -> None:
        self.page.evaluate(
            """([command, index]) => {
                 const w = window.jupyterapp.shell.currentWidget;
                 w.content.activeCellIndex = index;
                 w.content.deselectAll();
                 window.__labkitDone = undefined;
                 window.jupyterapp.commands.execute(command).then(
                   r => { window.__labkitDone = {ok: r}; },
                   e => { window.__labkitDone = {error: String(e)}; });
               }""", [command, index])
        self.page.wait_for_function("() => window.__labkitDone !== undefined",
                                    timeout=timeout * 1000, polling=100)
        # The command resolves when the last reply arrives; outputs may trail a little.
        deadline = time.monotonic() + 10
        while not self._kernel_idle() and time.monotonic() < deadline:
            time.sleep(0.05)

    def run_cell(self, index: int, timeout: float = 60.0) -> dict:
        """Run the cell at `index` and return its record (see :meth:`cells`)."""
        self._run("notebook:run-cell", index, timeout)
        return self.cells()[index]

    def run_code(self, index: int, source: str, timeout: float = 60.0) -> dict:
        """Replace cell `index` with `source` and run it; raises ``AssertionError`` with
        the cell's errors if it raised."""
        self.set_source(index, source)
        ran = self.run_cell(index, timeout)
        assert not ran["errors"], f"cell {index} raised: {ran['errors']}"
        return ran

    def run_all(self, timeout: float = 180.0) -> list[dict]:
        """Run every code cell top to bottom, going on past cells tagged ``raises-exception``.

        Returns the cells; raises ``AssertionError`` naming any cell that raised without
        the tag, or that never ran.
        """
        deadline = time.monotonic() + timeout
        start = 0
        while True:
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise TimeoutError(f"running all cells took over {timeout:.0f} s")
            self._run("notebook:run-all-below", start, remaining)
            cells = self.cells()
            pending = [c for c in cells if c["type"] == "code" and c["count"] is None
                       and c["source"].strip() and c["index"] >= start]
            if not pending:
                break
            before = [c for c in cells if c["index"] < pending[0]["index"] and c["errors"]]
            if not before or pending[0]["index"] == start:
                raise AssertionError(f"cell {pending[0]['index']} never ran; errors so far: "
                                     f"{[(c['index'], c['errors']) for c in before]}")
            start = pending[0]["index"]
        unexpected = [(c["index"], c["errors"]) for c in cells
                      if c["errors"] and "raises-exception" not in c["tags"]]
        assert not unexpected, f"cells raised without the raises-exception tag: {unexpected}"
        return cells

    def find_cell(self, grade_id: str) -> dict:
        for cell in self.cells():
            if cell["nbgrader"].get("grade_id") == grade_id:
                return cell
        raise LookupError(f"no cell with nbgrader grade_id {grade_id!r} in {self.path}")

    def set_source(self, index: int, source: str) -> None:
        """Replace the text of cell `index`, as a student typing into it would."""
        self.page.evaluate(
            """([index, source]) => window.jupyterapp.shell.currentWidget.content
                 .widgets[index].model.sharedModel.setSource(source)""", [index, source])

    def cell_locator(self, index: int) -> Any:
        return self.page.locator(".jp-Notebook .jp-Cell").nth(index)
