"""What a section returns: comparisons that agree or differ with a reason, checks, sizes and
the shared cache (seislvl.report.results)."""

from pathlib import Path

from seislvl.data import DataDir
from seislvl.report import Context, PaperValue, SectionResult, Settings, statement


def test_comparisons_build_the_explanation_only_where_they_differ():
    sec = SectionResult("s", "S")
    v = PaperValue("x", "45.4", "Hz", "Table 1")

    def never() -> str:
        raise AssertionError("an agreement builds no explanation")

    ok = sec.compare("a", v, 45.41, never)
    bad = sec.compare("b", v, 40.0, lambda: "the ground is 2.3 times softer")
    silent = sec.compare("c", v, 40.0)
    assert ok.status == "agrees" and ok.explanation == "" and not ok.unexplained
    assert bad.status == "differs" and bad.explanation == "the ground is 2.3 times softer"
    assert not bad.unexplained and silent.unexplained
    assert bad.relative_percent == (40.0 - 45.4) / 45.4 * 100
    d = bad.to_dict()
    assert d["status"] == "differs" and d["paper"]["source"] == "Table 1"
    assert sec.comparisons == [ok, bad, silent]


def test_checks_and_blocks():
    sec = SectionResult("s", "S")
    c = sec.check(statement("sect6.decimation"), True, "numbers", lambda: "not built: 1.0")
    n = sec.check(statement("sect51.two_modes"), False, "4 modes")
    assert c.status == "holds" and c.explanation == "" and n.unexplained
    sec.text("p")
    sec.table(["a"], [[1.0]])
    sec.figure("f.png", "caption", print, 1, k=2)
    assert [t.header for t in sec.tables] == [("a",)]
    (fig,) = sec.figures
    assert fig.args == (1,) and fig.kwargs == {"k": 2}


def test_settings_quick_is_smaller():
    q, f = Settings.for_mode(True), Settings.for_mode(False)
    assert q.quick and not f.quick
    for name in ("sweep_points", "inversion_draws", "calibration_draws", "layout_draws"):
        assert getattr(q, name) < getattr(f, name)
    assert f.inversion_draws == 1_000_000  # the paper's one million
    assert f.calibration_draws == 200  # the paper's 200
    assert set(q.to_dict()) == set(f.to_dict())


def test_shared_results_are_computed_once():
    ctx = Context(Settings.for_mode(True))
    calls = []
    for _ in range(3):
        assert ctx.shared("k", lambda: calls.append(1) or "value") == "value"
    assert calls == [1]


def test_real_file_says_where_or_why_not(tmp_path):
    (tmp_path / "RESP.XB.ELYSE.65.EHU").write_text("x")
    path, use = Context(Settings.for_mode(True), DataDir(tmp_path, "--data")).real_file(
        "sp_resp", "sect"
    )
    assert path == Path(tmp_path / "RESP.XB.ELYSE.65.EHU") and use.ran and "--data" in use.detail
    path, use = Context(Settings.for_mode(True), DataDir(tmp_path, "--data")).real_file(
        "vbb_inventory", "sect"
    )
    assert path is None and not use.ran and "is not in" in use.detail
    path, use = Context(Settings.for_mode(True)).real_file("sp_resp", "sect")
    assert path is None and "no data folder" in use.detail and "SEISLVL_DATA" in use.detail
