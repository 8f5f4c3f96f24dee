"""`seislvl reproduce`: the report has every section, with the paper's numbers beside ours."""

import json

import numpy as np
import pytest

from seislvl.cli import main
from seislvl.model import TABLE1, get_preset, validation_ladder
from seislvl.report.published import ladder_value, paper_value, table1_value


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    from conftest import insight_path

    data = insight_path("sp_resp").parent  # CI: fails if the shared data are missing
    out = tmp_path_factory.mktemp("report")
    assert main(["reproduce", "-o", str(out), "--quick", "--data", str(data)]) == 0
    return out


def test_files_written(report):
    html = (report / "index.html").read_text()
    for title in (
        "Table 1",
        "Fig. 10",
        "Fig. 11",
        "Fig. 12",
        "Fig. 16",
        "Sect. 5.1",
        "Figs. 13-15",
        "Eq. 22",
    ):
        assert title in html
    for name in (
        "fig10_ladder.png",
        "fig11_modes.png",
        "fig12_sweeps.png",
        "fig16_sensitivity.png",
        "fig23_rotation.png",
        "fig24_calibration_spectra.png",
        "fig25_calibration_traces.png",
        "fig26_phase_velocity.png",
        "layout_sensitivity.png",
    ):
        assert (report / name).stat().st_size > 5000
        assert name in html


def test_results_json_pairs_paper_and_model(report):
    res = json.loads((report / "results.json").read_text())
    rows = {r["row"]: r for r in res["table1"]}
    assert set(rows) == {1, 2, 3, 4, 5, 6}
    for n, r in rows.items():
        for col in ("tilt_x_deg", "tilt_y_deg"):
            assert r[col]["paper"] == table1_value(n, col).value
            assert table1_value(n, col).agrees(r[col]["model"])
    assert rows[1]["measured_hz"] == [45.4, 45.4]
    assert table1_value(1, "fx_hz").agrees(rows[1]["model_hz"][0])
    ladder = {s["step"]: s for s in res["ladder"]}
    steps = {s.key: s for s in validation_ladder()}
    assert ladder["b"]["paper_hz"] == ladder_value(steps["b"]).value
    assert ladder_value(steps["b"]).agrees(ladder["b"]["model_vertical_hz"])
    assert ladder_value(steps["c"]).agrees(res["ladder_step_c_massless_legs_hz"])
    assert res["two_modes_below_50hz_kv_g_range"]["fig13"]["lower_n_m"] > 1e6
    assert len(res["fig11"]["frequencies_hz"]) == 21
    assert set(res["fig16"]) == {"kh_g", "kv_g", "c_g"}
    tf = res["transfer_functions"]
    assert table1_value(1, "fx_hz").agrees(tf["fig13"]["peak_hz"][0])
    assert table1_value(6, "fx_hz").agrees(tf["fig15"]["peak_hz"][0])
    assert res["transfer_matrix"]["default layout"]["vbb_translation_cond"] < 1.5
    inv = {e["row"]: e for e in res["table1_inversions"]}
    assert inv[1]["kv_g_fixed"]["chi2_min"] < 1 and inv[6]["kv_g_fixed"]["chi2_min"] < 1
    # two frequencies: the 95 % acceptance of chi2 is 5.99 (row 3, 34.8/34.0 Hz on nearly
    # equal legs, reaches about 2.4: the shared-ground model splits the pair only through the
    # leg lengths)
    assert all(e["kv_g_free"]["chi2_min"] < 5.99 for e in inv.values())
    assert all(e["kv_g_fixed"]["chi2_min"] < 5.99 for e in inv.values())
    assert abs(inv[1]["published_fit"]["trade_off_residual"]) < 0.1
    assert paper_value("poulos_davis.ratio").agrees(res["poulos_davis"]["ratio"])
    fig8 = float(paper_value("fig8.psd_minus_tf_max_hz").value)  # Sect. 3.4: at most 0.3 Hz
    assert res["resonance_measurement"]["max_abs_diff_hz"] <= fig8
    assert (report / "fig8_psd_vs_tf.png").exists()
    pv = res["phase_velocity"]["10-20 Hz"]
    assert pv["plane wave, 300 m"] == pytest.approx(150, rel=0.02)
    for band in ("10-20 Hz", "30-40 Hz"):  # the ground frame equals the feet's plane fit
        v = res["phase_velocity"][band]
        assert v["1.13 m, six sensors, LVL response removed"] == pytest.approx(
            v["1.13 m, uncorrected"], rel=5e-3
        )
        ground = res["calibration"]["phase_velocity_ground"][band]
        assert ground["nominal"] == pytest.approx(v["1.13 m, uncorrected"], rel=5e-3)
    assert "vbb_dip_deg" in res["calibration"]["largest_error_sources"]


def test_cg_height_and_kh_p_sections(report):
    """The report shows how every Table 1 row depends on the CoG height and kv_g, and that
    kh_p is not arbitrary in this model (Sect. 4.1)."""
    res = json.loads((report / "results.json").read_text())
    dep = res["cg_height_dependence"]
    assert sorted(d["row"] for d in dep.values()) == [1, 2, 3, 4, 5, 6]
    for d in dep.values():
        grid = d["cg_height_m/kv_g_n_m"]
        flat = [grid[f"0.0/{kv:g}"][0] for kv in (5.5e5, 1e6, 1e7)]
        high = [grid[f"0.03/{kv:g}"][0] for kv in (5.5e5, 1e6, 1e7)]
        assert max(flat) / min(flat) - 1 < 2e-3 < max(high) / min(high) - 1
    f = [x[0] for x in res["kh_p_dependence"]["horizontal_frequencies_hz"]]
    assert np.all(np.diff(f) > 0) and f[-1] / f[0] > 1.2
    assert res["fig16_kv_g_spread_percent"] < 0.1
    html = (report / "index.html").read_text()
    assert "Centre-of-gravity height" in html and "selected arbitrarily" in html


def test_report_ran_on_the_real_data(report):
    """With --data every section that can use the InSight files ran on them, and the report
    says so (section, file, where it was found)."""
    res = json.loads((report / "results.json").read_text())
    real = res["real_data"]
    assert real["source"] == "--data"
    ran = {e["section"]: e for e in real["sections"]}
    assert all(e["ran"] for e in ran.values()), ran
    assert {"Sect. 6: data filtering", "Eq. 22: InSight VBB orientations"} <= set(ran)
    assert "InSight VBB orientations" in res["transfer_matrix"]
    assert res["decimation"]["alias_hz"] > 0
    html = (report / "index.html").read_text()
    assert "Real InSight data" in html and "Skipped" not in html


def test_sections_without_the_file_say_why(tmp_path, monkeypatch):
    from seislvl.report import reproduce

    empty = tmp_path / "empty"
    empty.mkdir()
    monkeypatch.setenv("SEISLVL_DATA", str(empty))
    rep = reproduce(tmp_path / "out", sections=["decimation"], figure_workers=0)
    (entry,) = rep.results["real_data"]["sections"]
    assert not entry["ran"] and "RESP.XB.ELYSE.65.EHU is not in" in entry["detail"]
    assert "SEISLVL_DATA" in entry["detail"]
    assert "decimation" not in rep.results
    assert "Skipped: " in (tmp_path / "out" / "index.html").read_text()


def test_sect_5_2_layout_sensitivity(report):
    """Sect. 5.2: the report shows, per unstated layout quantity, the lever arm and the
    rotation error, and the paper's ~10 % is reached by some variant (and not by the
    default, whose transverse lever arm is 2.4 mm)."""
    res = json.loads((report / "results.json").read_text())
    rows = {r["variant"]: r for r in res["layout_sensitivity"]}
    assert rows["default"]["lever_arm_mm"][1] == pytest.approx(2.41, abs=0.05)
    assert rows["default"]["rotation_error"]["10-20 Hz"] > 0.3
    assert any(not r["singular"] and r["rotation_error"]["10-20 Hz"] < 0.2 for r in rows.values())
    assert res["six_sensor_inversion"]["cond_T"] > 100
    pv = res["calibration"]["phase_velocity"]["10-20 Hz"]
    assert pv["true"] == 150.0 and pv["p5"] <= pv["median"] <= pv["p95"]
    inward = rows["VBB axes inwards (arms lean outwards)"]["ground_phase_velocity_p5_p95"]
    for lo, hi in inward.values():  # the variant with the paper's rotation error
        assert 130 < lo < 158.7 < hi < 185
    html = (report / "index.html").read_text()
    assert "ground-frame c p5-p95" in html and "LVL response removed" in html


def test_inversion_table_shows_the_curve_not_a_best_point(report):
    """A best point on the trade-off curve is noise (it moves by up to 100x between runs):
    the table gives the curve and the accepted ranges, and Fig. 21 says which run it is."""
    html = (report / "index.html").read_text()
    assert "accepted kh_g [N/m]" in html and "best kh_g" not in html
    assert "Table 1 row 3, the run with kv_g drawn too" in html


def test_every_difference_has_its_reason(report):
    """Each paper value is shown as agrees/differs; a difference (and a statement that does
    not hold) carries its explanation; the known ones are there."""
    res = json.loads((report / "results.json").read_text())
    assert res["unexplained"] == []
    comps = res["comparisons"]
    assert {c["status"] for c in comps} == {"agrees", "differs"}
    for c in comps:
        assert c["paper"]["source"] and c["paper"]["tolerance"] is not None
        assert (c["status"] == "differs") == bool(c["explanation"])
    fig14 = [c for c in comps if "fig14" in c["quantity"]]
    assert fig14 and all(c["status"] == "differs" and "leg 3" in c["explanation"] for c in fig14)
    # Sect. 5.1.1's C_g range: differs at its upper end, for the reason tests/test_ground.py
    # asserts on the library (the printed upper E gives a C_g that prints as 1.3e3)
    (cg,) = [c for c in comps if c["quantity"] == "C_g range"]
    assert cg["status"] == "differs" and "1.3e3" in cg["explanation"]
    (kh,) = [c for c in comps if c["quantity"] == "kh_g range"]
    assert kh["status"] == "agrees"
    fits = [c for c in comps if "(fig13)" in c["quantity"] or "(fig15)" in c["quantity"]]
    assert len(fits) == 4 and all(c["status"] == "agrees" for c in fits)
    for c in res["checks"]:
        assert (c["status"] == "does not hold") == bool(c["explanation"])
    (sing,) = res["transfer_matrix"]["default layout"]["singular"]
    assert sing["freq_hz"] == pytest.approx(4.40, abs=0.01)
    html = (report / "index.html").read_text()
    assert "angular acceleration about Y" in html and "Paper and model" in html


def test_run_metadata_and_contents(report):
    res = json.loads((report / "results.json").read_text())
    meta = res["metadata"]
    assert meta["mode"] == "quick" and meta["seislvl_version"] == res["seislvl_version"]
    assert meta["date_utc"].endswith("+00:00") and meta["command_line"]
    assert {"numpy", "scipy", "matplotlib", "numba", "obspy", "jinja2"} <= set(meta["libraries"])
    assert all(meta["data_files"].values()) and len(meta["data_files"]) == 3
    assert meta["settings"]["quick"] is True
    assert meta["sections"] == list(res["section_seconds"])
    html = (report / "index.html").read_text()
    assert "Contents" in html and 'href="#inversion"' in html and 'id="inversion"' in html
    assert "command line" in html and "numpy" in html


def test_one_section_with_its_progress_line(tmp_path, capsys):
    from seislvl.report import reproduce

    rep = reproduce(tmp_path / "one", quick=True, sections=["ground"], figure_workers=0)
    err = capsys.readouterr().err
    assert "reproduce: [1/1] ground:" in err
    assert [s.name for s in rep.section_results] == ["ground"]
    res = json.loads((rep.out_dir / "results.json").read_text())
    assert (
        "poulos_davis" in res and "table1" not in res and res["metadata"]["sections"] == ["ground"]
    )


def test_unknown_section_is_refused_before_anything_is_written(tmp_path):
    import inspect

    from seislvl.errors import ConfigError
    from seislvl.report import reproduce

    with pytest.raises(ConfigError) as err:
        reproduce(tmp_path / "none", sections=["fig99"])
    assert "table1" in str(err.value) and "layout-sensitivity" in str(err.value)
    assert not (tmp_path / "none").exists()
    params = inspect.signature(reproduce).parameters
    assert params["sections"].kind is inspect.Parameter.KEYWORD_ONLY
    assert params["sections"].default is None and params["quick"].default is False


def test_calibration_acceleration_is_compared_band_by_band(report):
    """The paper's 0.35 % lies between the two bands' values, which made a span comparison
    agree although neither band is within its tolerance: each band is now compared alone,
    both differ, and each reason is built from that band's numbers (its error, the leading
    sources alone, the weight of the platform's rotation there)."""
    res = json.loads((report / "results.json").read_text())
    summ = res["calibration"]["rms_ratio_median"]
    acc = [c for c in res["comparisons"] if c["quantity"].startswith("vertical acceleration")]
    assert [c["quantity"] for c in acc] == [
        "vertical acceleration RMS error, 10-20 Hz",
        "vertical acceleration RMS error, 30-40 Hz",
    ]
    for c, band in zip(acc, ("10-20 Hz", "30-40 Hz"), strict=True):
        assert c["model"] == pytest.approx(100 * summ[band][0])
        paper = paper_value("calibration.acceleration")
        assert c["paper"]["value"] == paper.value and c["paper"]["tolerance"] == paper.tolerance
        assert c["status"] == "differs" and not paper.agrees(c["model"])
        assert f"in {band}, the error is {c['model']:.2f} %" in c["explanation"]
    assert acc[0]["explanation"] != acc[1]["explanation"]
    html = (report / "index.html").read_text()
    assert "the acceleration error matches" not in html


def test_youngs_modulus_rows_for_both_relations(report):
    """The P-wave-modulus relation reproduces the paper's 13.8-35.3 MPa; the shear-wave
    relation the paper's words name gives 2 (1-nu)/(1-2nu) times more, shown as its own row
    that differs, with that factor as its reason."""
    res = json.loads((report / "results.json").read_text())
    rows = [c for c in res["comparisons"] if c["quantity"].startswith("E from")]
    assert [c["status"] for c in rows] == ["agrees", "differs"]
    nu = 0.22
    factor = 2 * (1 - nu) / (1 - 2 * nu)
    assert rows[1]["model"] == pytest.approx([x * factor for x in rows[0]["model"]], rel=1e-12)
    assert f"{factor:.3f} times" in rows[1]["explanation"]


def test_trade_off_check_holds_at_both_sample_sizes():
    """The Eq. 19 check held with the full report's 1e6 draws and failed with the quick
    report's 3e4 (row 2's 48 accepted draws spanned 0.288 decades of kh_g against a 0.30
    limit): with the shortfall a sample of that size may have, it holds at both sizes, and its
    evidence and verdict agree."""
    from seislvl.ground import monte_carlo

    row = TABLE1[1]
    config = get_preset("table1-2").config
    verdicts = []
    for draws in (30_000, 1_000_000):
        r = monte_carlo(config, (row.fx_hz, row.fy_hz), draws=draws, seed=2, progress=False)
        check = r.curve_check()
        assert check.on_curve and check.worst_residual < 0.05
        verdicts.append(check.holds)
        assert check.reason == ""
    assert verdicts == [True, True]
