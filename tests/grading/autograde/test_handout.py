"""``labkit feedback``: one page per student id, holding nothing of anyone else's."""

from __future__ import annotations

from term_class import CLASS, HIDDEN_INPUT_TEXTS, read_csv


def test_feedback_one_file_per_student(term: dict) -> None:
    out = term["root"] / "feedback"
    assert sorted(p.name for p in out.glob("*.html")) == sorted(f"{w}.html" for w in CLASS)
    index = read_csv(out / "index.csv")
    assert index[0] == ["id", "name", "email", "file", "points", "max_points"]
    assert len(index) == 20
    page = (out / "s06.html").read_text("utf-8")
    assert "penalty" in page and "1.6" in page
    for path in out.glob("*.html"):
        text = path.read_text("utf-8")
        assert "<script src" not in text and "http://" not in text and "https://" not in text
        for hidden in HIDDEN_INPUT_TEXTS:
            assert hidden not in text, (path.name, hidden)
        others = {f"Ada{n} " for n in range(1, 21)} - {f"Ada{int(path.stem[1:])} "}
        assert not any(other in text for other in others)
