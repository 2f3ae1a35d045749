"""The class report as one self-contained HTML page (``report.html``).

Everything is in the file: pictures are ``data:`` URIs, the style and the few lines of
script that sort the students table are inline, and a Content-Security-Policy lets the
page load nothing else (its one script is allowed by its hash, so text a student put in
a message could never run even if it escaped escaping). Links point at each student's
``feedback.html`` beside it, so the folder opens from disk.
"""

from __future__ import annotations

import base64
import hashlib
import html
from collections.abc import Mapping
from typing import Any
from urllib.parse import quote

from labkit.grading.autograde.report_stats import OUTCOMES
from labkit.grading.similarity import MATCHES_REFERENCE as _MATCHES

__all__ = ["render_page"]

_SYMBOLS = {"passed": "✔", "partial": "◐", "failed": "✘", "not attempted": "…", "error": "⚠",
            "timeout": "◴", "crashed": "✖", "memory": "M", "missing": "∅",
            "no result": "?"}
_STYLE = (
    "body{font-family:system-ui,sans-serif;max-width:70em;margin:1.5em auto;padding:0 1em;"
    "color:#222}h1{font-size:1.5em}h2{border-bottom:1px solid #ccc;margin-top:1.6em}"
    "h3{margin:.2em 0}table{border-collapse:collapse;margin:.4em 0}td,th{padding:.15em .6em;"
    "text-align:left;vertical-align:top;border-bottom:1px solid #eee}th{background:#f4f4f4}"
    "th[data-sort]{cursor:pointer;text-decoration:underline dotted}.num{text-align:right}"
    ".exercise{border:1px solid #ddd;border-radius:6px;padding:.6em 1em;margin:1em 0}"
    ".row{display:flex;flex-wrap:wrap;gap:1.5em;align-items:flex-start}"
    ".bar{display:inline-block;height:.8em;background:#4a7bb7;vertical-align:middle}"
    ".low .bar{background:#c0392b}.stands-out{background:#fdecea}.muted{color:#6b6b6b}"
    ".missing li{color:#8a4b00}.ungradable td{background:#fff4e5}"
    ".passed{color:#1b7f3b}.partial{color:#9a6700}.failed,.error,.crashed,.timed-out,"
    ".out-of-memory{color:#b3261e}.outcomes span{margin-right:.25em}code{font-size:.95em}")
_SCRIPT = (
    "document.querySelectorAll('th[data-sort]').forEach(function (th) {"
    "th.addEventListener('click', function () {"
    "var body = document.getElementById('graded'), key = th.dataset.sort;"
    "var descending = th.dataset.order !== 'desc';"
    "var rows = Array.prototype.slice.call(body.rows);"
    "rows.sort(function (a, b) {"
    "var c = key === 'total' ? a.dataset.total - b.dataset.total"
    " : a.dataset.name.localeCompare(b.dataset.name);"
    "return descending ? -c : c; });"
    "th.dataset.order = descending ? 'desc' : 'asc';"
    "rows.forEach(function (row) { body.appendChild(row); }); }); });")


def _e(value: Any) -> str:
    return html.escape(str(value), quote=True)


def _href(path: str) -> str:
    folder, _, page = path.rpartition("/")
    return _e(f"{quote(folder, safe='')}/{quote(page)}")


def _link(text: str, path: str | None) -> str:
    return f"<a href='{_href(path)}'>{_e(text)}</a>" if path else _e(text)


def _seconds(value: float | None) -> str:
    if value is None:
        return "not recorded"
    return f"{value * 1000:.0f} ms" if value < 1 else f"{value:.2f} s"


def _points(value: float | None) -> str:
    """Points to two decimals at most, as exercises' points are given (6.62, 0.46, 13)."""
    return "–" if value is None else f"{round(value, 2):g}"


def _lateness(late: Mapping[str, Any] | None) -> str:
    if not late:
        return ""
    if late["late_seconds"] <= 0:
        return "on time" + (f" (extension {_e(late['extension'])})" if late["extension"]
                            else "")
    hours = late["late_seconds"] / 3600
    span = f"{hours / 24:.1f} d" if hours >= 24 else f"{hours:.1f} h"
    return (f"late {span}: −{_points(late['penalty_points'])} "
            f"({100 * late['penalty']:g} %), {_points(late['after_penalty'])} after it")


def _rate(part: int, whole: int, *, low: float = -1.0) -> str:
    share = part / whole if whole else 0.0
    css = " class='low'" if whole and share < low else ""
    return (f"<td class='num'>{part}/{whole}</td><td{css}><span class='bar' "
            f"style='width:{6 * share:.2f}em'></span> {100 * share:.0f}%</td>")


def _exercise(exercise: Mapping[str, Any], image: str | None,
              inputs: Mapping[str, str] | None = None) -> str:
    """One exercise's card.

    `inputs`: the hidden cases' inputs, from the bundle (this page is the instructor's;
    feedback never shows them).
    """
    inputs = inputs or {}
    name = exercise["id"]
    counts, total = exercise["outcomes"], exercise["submissions"]
    rows = "".join(f"<tr><td class='{k.replace(' ', '-')}'>{_SYMBOLS.get(k, '')} {_e(k)}</td>"
                   f"{_rate(v, total)}</tr>"
                   for k, v in counts.items() if v or k in OUTCOMES[:7])
    picture = (f"<img src='{image}' alt='points histogram of {_e(name)}' width='324' "
               "height='180'>" if image else "<p class='muted'>no points to draw</p>")
    parts = [f"<article class='exercise' id='{_e('ex-' + name)}'><h3>{_e(name)}</h3>"
             f"<p class='muted'>{_e(exercise['notebook'] or 'notebook unknown')} · full marks "
             f"{_points(exercise['max_points'])} · {total} submission(s) · mean "
             f"{_points(exercise['points']['mean'])} · median run time "
             f"{_seconds(exercise['median_seconds'])}</p><div class='row'>{picture}"
             f"<table class='outcomes'><tr><th>outcome</th><th colspan='2'>submissions</th>"
             f"</tr>{rows}</table></div>"]
    if exercise["cases"]:
        parts.append("<table class='cases'><tr><th>case</th><th>kind</th><th colspan='2'>"
                     "passed (of those whose code ran)</th><th></th><th>hidden input (from "
                     "the bundle; students never see it)</th></tr>")
        for case in exercise["cases"]:
            flag = "⚠ far below the other cases" if case["stands_out"] else ""
            parts.append(f"<tr class='{'stands-out' if flag else ''}'><td>{_e(case['name'])}"
                         f"</td><td>{'hidden' if case['hidden'] else 'public'}</td>"
                         f"{_rate(case['passed'], case['ran'], low=0.5)}<td>{flag}</td>"
                         f"<td class='hidden-input'><code>{_e(inputs.get(case['name'], ''))}"
                         "</code></td></tr>")
        parts.append("</table>")
    if exercise["failures"]:
        parts.append("<table class='failures'><tr><th>commonest failures</th><th>cases</th>"
                     "<th class='num'>students</th><th>for example</th></tr>")
        for failure in exercise["failures"]:
            example = failure["example"]
            parts.append(f"<tr><td><code>{_e(failure['message'])}</code></td>"
                         f"<td>{_e(', '.join(failure['cases']) or '(the whole exercise)')}</td>"
                         f"<td class='num'>{failure['students']}</td>"
                         f"<td>{_link(example['submission'], example['feedback'])}</td></tr>")
        parts.append("</table>")
        if exercise["more_failures"]:
            parts.append(f"<p class='muted'>and {exercise['more_failures']} rarer "
                         "message(s)</p>")
    return "".join(parts) + "</article>"


def _students(summary: Mapping[str, Any]) -> str:
    parts = ["<table id='students'><thead><tr><th data-sort='name'>submission</th>"
             "<th>student</th><th>notebook</th><th data-sort='total' class='num'>total "
             "(raw)</th><th>late</th><th>exercises</th></tr></thead><tbody id='ungradable'>"]
    graded = []
    for student in summary["students"]:
        link = _link(student["submission"], student["feedback"])
        if student["ungradable"] is not None:
            parts.append(f"<tr class='ungradable'><td>{link}</td><td>"
                         f"{_e(student.get('student') or '')}</td><td colspan='4'>not graded: "
                         f"{_e(student['ungradable'])}</td></tr>")
            continue
        marks = "".join(f"<span class='{o.replace(' ', '-')}' title='{_e(k)}: {_e(o)}'>"
                        f"{_SYMBOLS.get(o, '?')}</span>" for k, o in student["outcomes"].items())
        graded.append(f"<tr data-name='{_e(student['submission'])}' "
                      f"data-total='{student['points']:.6g}'><td>{link}</td>"
                      f"<td>{_e(student.get('student') or '')}</td>"
                      f"<td>{_e(student['notebook'] or '')}</td><td class='num'>"
                      f"{_points(student['points'])} / {_points(student['max_points'])}</td>"
                      f"<td>{_lateness(student.get('late'))}</td>"
                      f"<td class='outcomes'>{marks}</td></tr>")
    parts.append("</tbody><tbody id='graded'>" + "".join(graded) + "</tbody></table>")
    legend = " · ".join(f"{s} {_e(k)}" for k, s in _SYMBOLS.items())
    return "".join(parts) + f"<p class='muted'>{legend}. Click a heading to sort.</p>"


def _similarity(exercises: list[Mapping[str, Any]]) -> str:
    """Write per exercise the answers equal to labkit's reference, then the groups.

    A group is the students whose answers are the same once names, comments, layout and
    literals are normalised.
    """
    parts = ["<p class='muted'>Each answer (a Python function, or a shader's text) is "
             "compared with labkit's reference and with every other answer after normalising "
             "names, comments, layout and the way literals are written. Short answers "
             "coincide by chance more often; the size is the answer's count of syntax nodes "
             "(Python) or tokens (GLSL). Students see only whether theirs matches labkit's "
             "reference, never who else gave it.</p>"]
    for exercise in exercises:
        found = exercise["similarity"]
        matches, groups = found["matches_reference"], found["groups"]
        parts.append(f"<h3>{_e(exercise['id'])}</h3><p class='muted'>{found['compared']} "
                     "answer(s) compared</p>")
        if matches:
            parts.append(f"<p><b>{_e(_MATCHES)}</b> ({len(matches)}): " + ", ".join(
                _link(s["submission"], s["feedback"]) for s in matches) + "</p>")
        if groups:
            parts.append("<table class='similar'><tr><th class='num'>students</th>"
                         "<th class='num'>size</th><th>the same answer</th></tr>")
            for group in groups:
                label = f" ({_e(_MATCHES)})" if group["reference"] else ""
                parts.append(f"<tr><td class='num'>{len(group['students'])}</td><td "
                             f"class='num'>{group['size']}</td><td>" + ", ".join(
                                 _link(s["submission"], s["feedback"])
                                 for s in group["students"]) + f"{label}</td></tr>")
            parts.append("</table>")
        elif not matches:
            parts.append("<p>No two answers are the same.</p>")
    return "".join(parts)


def _limits(limits: Mapping[str, Any]) -> str:
    def number(key: str) -> str:
        value = limits[key]
        return f"{value:g}" if isinstance(value, (int, float)) else str(value)

    parts = [f"{number('timeout')} s" if "timeout" in limits else "",
             f"{number('memory_mb')} MB memory" if "memory_mb" in limits else "",
             f"{number('disk_mb')} MB disk" if "disk_mb" in limits else ""]
    return _e(", ".join(p for p in parts if p) or "not recorded")


def _runs(runs: list[Mapping[str, Any]]) -> str:
    if not runs:
        return "<p class='muted'>No run is recorded in runs.json.</p>"
    parts = ["<table class='runs'><tr><th>started (UTC)</th><th class='num'>took</th>"
             "<th>submissions</th><th class='num'>workers</th><th>sandbox layers</th>"
             "<th>limits per exercise</th><th>labkit</th></tr>"]
    for run in list(reversed(runs))[:20]:
        limits = run.get("limits") or {}
        layers = ", ".join(map(str, run.get("sandbox") or ()))
        parts.append(
            f"<tr><td>{_e(run.get('started_at', '?'))}</td><td class='num'>"
            f"{_seconds(run.get('seconds'))}</td><td>{_e(run.get('graded', '?'))} graded, "
            f"{_e(run.get('skipped', '?'))} already graded</td><td class='num'>"
            f"{_e(run.get('workers', '?'))}</td><td>{_e(layers)}"
            f"</td><td>{_limits(limits)}</td><td>{_e(run.get('labkit', '?'))}</td></tr>")
    more = f"<p class='muted'>and {len(runs) - 20} earlier run(s)</p>" if len(runs) > 20 else ""
    return "".join(parts) + "</table>" + more


def render_page(summary: Mapping[str, Any], images: Mapping[str, str],
                inputs: Mapping[str, Mapping[str, str]] | None = None) -> str:
    """Render the class report's page.

    From :func:`~labkit.grading.autograde.report_stats.summarise`'s figures and the
    histograms (``"exercise:<id>"`` and ``"notebook:<name>"`` keys).
    """
    counts = summary["submissions"]
    digest = base64.b64encode(hashlib.sha256(_SCRIPT.encode()).digest()).decode()
    policy = (f"default-src 'none'; img-src data:; style-src 'unsafe-inline'; "
              f"script-src 'sha256-{digest}'")
    parts = [f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
             f"<meta http-equiv='Content-Security-Policy' content=\"{policy}\">"
             f"<title>Class report: {counts['total']} submissions</title><style>{_STYLE}"
             f"</style></head><body><h1>Class report</h1><p>{counts['total']} submission(s): "
             f"{counts['graded']} graded, {counts['ungradable']} could not be graded. Written "
             f"{_e(summary['generated_at'])} by labkit {_e(summary['labkit'])}; the same "
             "figures are in <code>summary.json</code>.</p>"]
    if summary["missing"]:
        parts.append("<section id='missing'><h2>What is missing</h2><ul class='missing'>"
                     + "".join(f"<li>{_e(line)}</li>" for line in summary["missing"])
                     + "</ul></section>")
    parts.append("<section id='notebooks'><h2>Notebooks</h2><div class='row'>")
    for notebook in summary["notebooks"]:
        image = images.get(f"notebook:{notebook['name']}")
        picture = (f"<img src='{image}' alt='totals of {_e(notebook['name'])}' width='324' "
                   "height='180'>" if image else "")
        parts.append(f"<div><h3>{_e(notebook['name'])}</h3><p>{notebook['submissions']} "
                     f"graded · full marks {_points(notebook['max_points'])} · mean "
                     f"{_points(notebook['mean_points'])} · median "
                     f"{_points(notebook['median_points'])}</p>{picture}</div>")
    parts.append("</div></section><section id='exercises'><h2>Exercises</h2>")
    parts += [_exercise(e, images.get(f"exercise:{e['id']}"), (inputs or {}).get(e["id"], {}))
              for e in summary["exercises"]]
    parts.append("</section><section id='similarity'><h2>Similarity</h2>"
                 f"{_similarity(summary['exercises'])}</section>"
                 f"<section><h2>Students</h2>{_students(summary)}</section>"
                 f"<section id='runs'><h2>Grading runs</h2>{_runs(summary['runs'])}</section>"
                 f"<script>{_SCRIPT}</script></body></html>\n")
    return "".join(parts)
