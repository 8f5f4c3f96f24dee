"""Rendering: figures drawn in a helper process or here, the HTML from its template, and
results.json (seislvl.report.render)."""

import json

import numpy as np

from seislvl.report import PaperValue, SectionResult, statement
from seislvl.report.figures import histogram_figure
from seislvl.report.render import FigureRenderer, render_html, write_json
from seislvl.report.results import FigureSpec


def test_json_has_no_nan_and_plain_lists(tmp_path):
    write_json(
        tmp_path / "r.json",
        {"a": np.array([1.0, np.nan]), "b": np.float64(np.inf), "c": {"d": (np.int64(2), 3.5)}},
    )
    assert json.loads((tmp_path / "r.json").read_text()) == {
        "a": [1.0, None],
        "b": None,
        "c": {"d": [2, 3.5]},
    }


def _specs(n):
    rng = np.random.default_rng(0)
    return [
        FigureSpec(f"h{k}.png", f"h{k}", histogram_figure, (rng.normal(0, 0.1, 50), 0.3))
        for k in range(n)
    ]


def test_figures_in_this_process_and_in_the_helper(tmp_path):
    for workers in (0, 1):
        out = tmp_path / str(workers)
        out.mkdir()
        with FigureRenderer(out, workers=workers) as r:
            assert r.parallel == (workers > 0)
            for spec in _specs(5):
                r.submit(spec)
        assert r.written == [f"h{k}.png" for k in range(5)]  # submission order
        assert all((out / f"h{k}.png").stat().st_size > 5000 for k in range(5))


def test_helper_runs_other_work(tmp_path):
    with FigureRenderer(tmp_path, workers=1) as r:
        fut = r.call(sorted, [3, 1, 2])
        assert fut is not None and fut.result() == [1, 2, 3]
    with FigureRenderer(tmp_path, workers=0) as r:
        assert r.call(sorted, [1]) is None  # no helper: the caller runs it


def test_html_marks_a_difference_without_a_reason(tmp_path):
    sec = SectionResult("demo", "Demo section")
    sec.text("a <b> paragraph")
    sec.table(["x", "y"], [[1.23456, float("nan")]])
    v = PaperValue("v", "10", "Hz", "Table 9")
    sec.compare("explained", v, 20.0, lambda: "because the legs are 1.7 times softer")
    sec.compare("silent", v, 20.0)
    sec.check(statement("sect6.decimation"), True, "evidence")
    render_html(
        tmp_path / "index.html",
        title="T",
        metadata=[("mode", "quick")],
        sections=[("model", sec)],
        stages=("model",),
        real_data={"data_dir": None, "source": None, "sections": []},
    )
    html = (tmp_path / "index.html").read_text()
    assert "a &lt;b&gt; paragraph" in html  # escaped
    assert "<td>1.235</td><td></td>" in html
    assert 'href="#demo"' in html and "Contents" in html and "mode" in html
    assert "because the legs are 1.7 times softer" in html
    assert "(no explanation)" in html and 'class="unexplained"' in html
    text = " ".join(html.split())
    assert "0 values agree and 2 differ" in text and "1 without an explanation" in text
    assert "1 statement holds and 0 do not" in text  # singular where it is one
    assert "Real InSight data" in html


def test_numbers_in_significant_figures_round_off_and_not_applicable(tmp_path):
    """The report printed "+34232.18" (5 % against 1717 %), "6.789e-14" for a percentage
    that is zero to round-off and "7.057e-29" for a share; a diff against a paper value of 0
    was left empty."""
    from seislvl.report.numbers import ROUND_OFF, round_off

    sec = SectionResult("demo", "Demo section")
    sec.table(
        ["error", "acceleration [%]", "share", "diff %"],
        [["a", 6.789e-14, round_off(7.057e-29), float("nan")], ["b", 0.03473, 0.9897, -22.46],
         ["c", 1.5, 0.5, 5.79]],
    )  # fmt: skip
    spread = PaperValue("spread", "5", "%", "Fig. 26")
    hz = PaperValue("f", "36.1", "Hz", "Table 1")
    tilt = PaperValue("tilt", "0.0", "deg", "Table 1")
    band = PaperValue("E", "13.8-35.3", "MPa", "Sect. 5.1.1")
    sec.compare("spread", spread, 1716.6, lambda: "the rotation error is 83.2 %")
    sec.compare("peak", hz, 27.99, lambda: "the legs are 1.82 times too soft")
    sec.compare("tilt", tilt, 0.0)
    sec.compare("range", band, (38.4, 98.4), lambda: "Vs taken for V: 2.78 times")
    render_html(
        tmp_path / "index.html", title="T", metadata=[], sections=[("model", sec)],
        stages=("model",), real_data={"data_dir": None, "source": None, "sections": []},
    )  # fmt: skip
    html = (tmp_path / "index.html").read_text()
    floor = f"&lt; {100 * ROUND_OFF:g}"
    assert f"<td>a</td><td>{floor}</td><td>&lt; {ROUND_OFF:g}</td><td>n/a</td>" in html
    assert "<td>b</td><td>0.0347</td><td>0.9897</td><td>-22.5</td>" in html
    assert "<td>c</td><td>1.50</td><td>0.5</td><td>+5.79</td>" in html  # a diff: signed
    assert "<td>+1710 pp</td>" in html  # percentage points, not +34232.18
    assert "<td>-22.5 %</td>" in html  # (27.99 - 36.1) / 36.1, three figures
    assert html.count("<td>n/a</td>") == 3  # the table's NaN, against 0, a range
    assert "e-14" not in html and "e-29" not in html and "34232" not in html


def test_significant_figures():
    from seislvl.report.numbers import percent_text, significant

    assert significant(34232.18) == "34200" and significant(0.5116) == "0.512"
    assert significant(-0.0022729) == "-0.00227" and significant(999.7) == "1000"
    assert significant(1.0) == "1.00" and significant(0.0) == "0"
    assert significant(7.057e-29) == "7.06e-29" and significant(2.5e7, 2) == "2.5e+07"
    assert percent_text(-1e-13) == "< 1e-10" and percent_text(0.0) == "0"
    assert percent_text(12.345, sign=True) == "+12.3"
