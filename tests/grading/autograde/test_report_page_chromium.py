"""The class report in a real browser: Debian's Chromium opens RESULTS/report.html from
disk (no server), and everything on it works offline: the page renders, every picture
loads, every student link opens that student's feedback page, the students table sorts
by total, and the page's content policy blocks nothing it needs. A screenshot goes to
``tests/_artifacts/report/``.
"""

from __future__ import annotations

import sys
from pathlib import Path
from urllib.parse import urlparse
from urllib.request import url2pathname

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "browser"))
import e2e_servers as servers

pytestmark = [pytest.mark.browser, pytest.mark.slow]


@pytest.fixture(scope="module")
def chromium_path() -> str:
    return servers.require_chromium()


def test_report_page_in_chromium(chromium_path: str, graded_class: dict) -> None:
    results = graded_class["results"]
    artifacts = servers.ARTIFACTS / "report"
    with servers.chromium(chromium_path, artifacts) as context:
        page = context.new_page()
        problems: list[str] = []
        page.on("console", lambda m: problems.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda exc: problems.append(str(exc)))
        page.on("requestfailed", lambda r: problems.append(f"request failed: {r.url}"))
        page.goto((results / "report.html").as_uri())
        assert page.title() == "Class report: 60 submissions"
        assert page.locator("article.exercise").count() == 2
        assert page.locator("#missing li").count() >= 2
        assert page.locator("#ungradable tr").count() == 3
        assert page.locator("#graded tr").count() == 57

        images = page.eval_on_selector_all(
            "img", "els => els.map(e => [e.complete, e.naturalWidth, e.naturalHeight])")
        assert len(images) == 3
        assert all(done and width > 100 and height > 50 for done, width, height in images)

        links = sorted(set(page.eval_on_selector_all("a[href]", "els => els.map(e => e.href)")))
        assert len(links) == 60  # every student, the failures' examples among them
        visit = context.new_page()
        for link in links:
            assert urlparse(link).scheme == "file", link
            assert Path(url2pathname(urlparse(link).path)).is_file(), link
            visit.goto(link)
            assert visit.title().startswith("Feedback: "), link
        visit.close()

        total = page.locator("th[data-sort='total']")
        total.click()
        down = page.eval_on_selector_all("#graded tr", "rows => rows.map(r => +r.dataset.total)")
        assert down == sorted(down, reverse=True) and down[0] == 4.0
        total.click()
        up = page.eval_on_selector_all("#graded tr", "rows => rows.map(r => +r.dataset.total)")
        assert up == sorted(up) and up[0] == 0.0
        page.locator("th[data-sort='name']").click()
        names = page.eval_on_selector_all("#graded tr", "rows => rows.map(r => r.dataset.name)")
        assert sorted(names, reverse=True) == names
        page.screenshot(path=str(artifacts / "report.png"), full_page=True)
        assert not problems, problems
