"""report.md includes the sleeve study (examples/sleeve_study.py) when it was run into
DIR/sleeve: its figure and its table."""

from coupling import report

TABLE = ("| case | plunger max [mm] |\n| --- | --- |\n| steel 4 mm, mu = 0 | 6.512 |\n")


def test_sleeve_section_has_the_figure_and_the_table():
    text = "\n".join(report.sleeve_section(TABLE))
    assert "![sleeve study](sleeve/sleeve_study.png)" in text
    assert "| steel 4 mm, mu = 0 | 6.512 |" in text


def test_write_report_includes_the_sleeve_study_only_when_present(tmp_path, monkeypatch):
    seen = []
    monkeypatch.setattr(report, "report_text",
                        lambda numbers, table=None, sensitivity=None, sleeve=None:
                        seen.append(sleeve) or "report\n")
    report.write_report(tmp_path, {})
    (tmp_path / "sleeve").mkdir()
    (tmp_path / "sleeve" / "sleeve_study.md").write_text(TABLE)
    report.write_report(tmp_path, {})
    assert seen == [None, TABLE]
