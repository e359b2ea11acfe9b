"""The report machinery of validation/: sections round-trip through docs/validation.md's markers, and the
summary counts every row (validation.report)."""

from validation.report import Row, Section, _parse_sections, _section_md, write_report
from validation.runner import CASE_MODULES, CASES


def test_every_case_module_registers_in_report_order():
    assert len(CASE_MODULES) == len(CASES)
    assert list(CASES) == ["v1_330", "sweeps", "v2", "light", "hingeless", "structure"]


def test_section_round_trips_through_its_markers():
    rows = [Row("000 fig. 8", "a | statement", "seed", "model", "yes", "why\nnot")]
    md = _section_md(Section("v1_330", "Title", "Body text.", rows, 3.0))
    name, (chunk, back) = next(iter(_parse_sections(md).items()))
    assert name == "v1_330" and chunk == md and back == rows
    assert "| 000 fig. 8 | a / statement | seed | model | **yes** | why not |" in md


def test_write_report_keeps_old_sections_and_counts_rows(tmp_path):
    path = tmp_path / "validation.md"
    one = Section("structure", CASES["structure"][0], "B.", [Row("s", "t", "v", "m", "no", "w")])
    write_report(path, {"structure": one}, quick=True)
    two = Section("v1_330", CASES["v1_330"][0], "A.", [Row("s", "t", "v", "m", "yes", "w")])
    write_report(path, {"v1_330": two}, quick=True)      # structure kept from the file
    text = path.read_text(encoding="utf-8")
    assert "Agreement counts: yes 1, partly 0, no 1, not yet 4." in text
    assert text.index("section:v1_330") < text.index("section:structure")
