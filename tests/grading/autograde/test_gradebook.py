"""``labkit gradebook``: the term's grades in Canvas, Moodle and plain CSV layouts."""

from __future__ import annotations

import pytest
from term_class import expected_points


def test_canvas_gradebook_layout(term: dict) -> None:
    book = term["books"]["canvas"]
    assert book[0] == ["Student", "ID", "SIS User ID", "SIS Login ID", "Section", "fixture",
                       "Final Points"]
    assert book[1] == ["Points Possible", "", "", "", "", "2", "2"]
    rows = book[2:]
    assert [r[2] for r in rows] == [f"s{n:02d}" for n in range(1, 21)]  # roster order
    assert rows[0][:5] == ["Student1, Ada1", "1001", "s01", "s01@uni.example", "A"]
    expected = expected_points(term)
    for row in rows:
        assert float(row[5]) == pytest.approx(expected[row[2]]) == pytest.approx(float(row[6]))
    assert {r[2]: r[5] for r in rows}["s06"] == "1.6"


def test_moodle_gradebook_layout(term: dict) -> None:
    book = term["books"]["moodle"]
    assert book[0] == ["First name", "Last name", "ID number", "Email address",
                       "Assignment: fixture (Real)", "Course total (Real)"]
    assert len(book) == 21
    expected = expected_points(term)
    for row in book[1:]:
        assert float(row[4]) == pytest.approx(expected[row[2]]) == pytest.approx(float(row[5]))
    assert book[20][:4] == ["Ada20", "Student20", "s20", "s20@uni.example"]


def test_csv_gradebook_keeps_raw_penalty_and_notes(term: dict) -> None:
    book = term["books"]["csv"]
    assert book[0] == ["id", "name", "email", "fixture", "fixture raw", "fixture late penalty",
                       "fixture note", "total", "max total"]
    rows = {r[0]: r for r in book[1:]}
    assert len(rows) == 20
    assert rows["s20"][3:7] == ["0", "0", "0", "missing"]
    assert rows["s06"][3:6] == ["1.6", "2", "0.4"] and "late" in rows["s06"][6]
    assert rows["s05"][6] == ""  # the extension covers it
    assert rows["s03"][3] == "2"  # the regrade counts
    assert all(r[8] == "2" for r in rows.values())
