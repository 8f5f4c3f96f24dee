"""Command line: output formats and one-line errors with exit code 2."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from seislvl.cli import main
from seislvl.model import PRESETS, eigenmodes, get_preset, load_config


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_presets_table_and_json(capsys):
    code, out, _ = run(capsys, "presets")
    assert code == 0 and "fig13" in out and "mars-nominal" in out
    code, out, _ = run(capsys, "presets", "--json")
    data = json.loads(out)
    assert {d["name"] for d in data} == set(PRESETS)
    assert next(d for d in data if d["name"] == "fig13")["measured"]["fx_hz"] == 45.4


def test_modes_table(capsys):
    code, out, _ = run(capsys, "modes", "--preset", "fig13")
    assert code == 0
    lines = out.splitlines()
    assert len(lines) == 1 + 21 + 1
    starred = [line for line in lines[1:-1] if line.endswith("*")]
    assert len(starred) == 2 and all("platform horizontal translation" in x for x in starred)


def test_modes_json_with_set(capsys):
    code, out, _ = run(capsys, "modes", "--preset", "fig13", "--set", "kh_g=1e5", "--json")
    data = json.loads(out)
    assert code == 0
    assert set(data) >= {"frequencies_hz", "labels", "platform_share", "horizontal_pair"}
    code2, out2, _ = run(capsys, "modes", "--preset", "fig13", "--json")
    assert code2 == 0
    low = [data["frequencies_hz"][i] for i in data["horizontal_pair"]]
    high = [json.loads(out2)["frequencies_hz"][i] for i in json.loads(out2)["horizontal_pair"]]
    assert max(low) < min(high)


def test_modes_translation_only(capsys):
    code, out, _ = run(capsys, "modes", "--translation-only", "--json")
    assert code == 0
    assert len(json.loads(out)["frequencies_hz"]) == 12


def test_config_file_round_trip(capsys, tmp_path):
    path = tmp_path / "c.toml"
    code, _, _ = run(capsys, "config", "--preset", "fig14", "-o", str(path))
    assert code == 0 and load_config(path) == PRESETS["fig14"].config
    code, out, _ = run(capsys, "modes", "--config", str(path), "--json")
    assert code == 0 and len(json.loads(out)["labels"]) == 21


def test_sweep_json_and_plot(capsys, tmp_path):
    png = tmp_path / "s.png"
    code, out, _ = run(
        capsys,
        "sweep",
        "kh_g",
        "--min",
        "1e4",
        "--max",
        "1e6",
        "--n",
        "4",
        "--json",
        "--plot",
        str(png),
    )
    data = json.loads(out)
    assert code == 0 and len(data["values"]) == 4 and data["values"][0] == pytest.approx(1e4)
    assert png.stat().st_size > 1000
    code, out, _ = run(capsys, "sweep", "mass", "--n", "3")
    assert code == 0 and len(out.splitlines()) == 4


def test_tilt_and_level(capsys):
    code, out, _ = run(capsys, "tilt", "0.0788", "0.1333", "0.11", "--json")
    t = json.loads(out)
    assert t["tilt_x_deg"] == pytest.approx(12.9, abs=0.2)
    code, out, _ = run(capsys, "level", "--tilt-x", "15", "--json")
    assert code == 0
    assert json.loads(out)["leg_lengths_m"][1] == pytest.approx(0.1257, abs=5e-5)


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["modes", "--preset", "nope"], "preset"),
        (["modes", "--set", "kh_g=-1"], "kh_g[0]"),
        (["modes", "--set", "kh_g"], "FIELD=VALUE"),
        (["modes", "--set", "foo=1"], "foo"),
        (["modes", "--set", "leg_lengths_m=0.3"], "leg_lengths_m[0]"),
        (["modes", "--config", "/nonexistent.toml"], "config file"),
        (["sweep", "kh_g", "--min", "-1"], "--min"),
        (["sweep", "kh_g", "--n", "1"], "--n"),
        (["level", "--tilt-x", "20"], "15"),
        (["bogus"], "invalid choice"),
    ],
)
def test_errors_are_one_line_exit_2(capsys, argv, needle):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert out == ""
    assert len(err.strip().splitlines()) == 1 and needle in err


def test_console_script_entry_point():
    proc = subprocess.run(
        [sys.executable, "-m", "seislvl.cli.commands", "modes", "--set", "q=0"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2 and "q: invalid value 0.0" in proc.stderr


def test_tf_summary_json_csv_and_plot(capsys, tmp_path):
    code, out, _ = run(capsys, "tf", "--preset", "fig13", "--n", "2000")
    assert code == 0 and "platform x" in out and "45." in out
    code, out, _ = run(capsys, "tf", "--output", "SP1", "--n", "5", "--json")
    data = json.loads(out)
    assert code == 0 and data["outputs"] == ["SP1"] and len(data["gain"][0][0]) == 5
    measured = tmp_path / "m.csv"
    measured.write_text("freq_hz,gain\n10,1.1\n40,5.0\n45,20.0\n")
    csv, png = tmp_path / "tf.csv", tmp_path / "tf.png"
    code, _, _ = run(
        capsys,
        "tf",
        "--input",
        "foot2",
        "--output",
        "0.05,0,0",
        "--n",
        "50",
        "--csv",
        str(csv),
        "--plot",
        str(png),
        "--measured",
        str(measured),
    )
    assert code == 0 and png.stat().st_size > 1000
    table = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert table.shape == (50, 1 + 2 * 3 * 3)
    assert "gain point x / foot2 x" in csv.read_text().splitlines()[0]


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["tf", "--output", "nowhere"], "--output"),
        (["tf", "--fmin", "10", "--fmax", "1"], "--fmin"),
        (["tf", "--plot", "x.png", "--measured", "/nonexistent.csv"], "measured file"),
    ],
)
def test_tf_errors(capsys, argv, needle):
    code, _, err = run(capsys, *argv)
    assert code == 2 and needle in err


def test_response_command_writes_stationxml(capsys, tmp_path, vbb_inventory_path, sp_resp_path):
    import obspy

    out = tmp_path / "o.xml"
    code, text, _ = run(
        capsys,
        "response",
        "--inventory",
        str(vbb_inventory_path),
        "--channel",
        "XB.ELYSE.03.BHW",
        "--preset",
        "fig13",
        "-o",
        str(out),
    )
    assert code == 0 and "VBB W" in text
    assert "orientation: inventory azimuth 255 deg, dip -29.7 deg" in text
    assert "read back with ObsPy" in text
    inv = obspy.read_inventory(str(out))
    stages = inv.select(channel="BHU")[0][0][0].response.response_stages
    assert len(stages) == 6  # only the chosen channel gets the stage
    stages = inv.select(channel="BHW")[0][0][0].response.response_stages
    assert stages[0].name == "LVL" and len(stages) == 7 and stages[0].normalization_factor > 0
    code, _, err = run(
        capsys,
        "response",
        "--inventory",
        str(sp_resp_path),
        "--channel",
        "XB.ELYSE.65.EHU",
        "-o",
        str(out),
    )
    assert code == 2 and "--sensor" in err
    # a bare file name is found in the data folder (--data); low Q is refused with numbers
    # (on a VBB channel: it sees the horizontal resonance; SP1 is the vertical SP)
    code, text, err = run(
        capsys,
        "response",
        "--inventory",
        vbb_inventory_path.name,
        "--data",
        str(vbb_inventory_path.parent),
        "--channel",
        "XB.ELYSE.03.BHU",
        "--set",
        "q=5",
        "-o",
        str(tmp_path / "lowq.xml"),
    )
    assert code == 2 and "LVL stage read back" in err and "nothing written" in err
    assert len(err.strip().splitlines()) == 1 and not (tmp_path / "lowq.xml").exists()
    code, _, err = run(
        capsys, "response", "--inventory", "x.xml", "--data", "/nonexistent", "-o", str(out)
    )
    assert code == 2 and "--data" in err
    code, _, err = run(capsys, "response", "--inventory", str(vbb_inventory_path), "-o", str(out))
    assert code == 2 and err.startswith("seislvl: error: --channel") and "XB.ELYSE.03.BHV" in err


def test_invert_and_ground_commands(capsys, tmp_path):
    png = tmp_path / "f21.png"
    code, out, _ = run(
        capsys,
        "invert",
        "--preset",
        "table1-1",
        "--fx",
        "45.4",
        "--fy",
        "45.4",
        "--draws",
        "20000",
        "--quiet",
        "--plot",
        str(png),
    )
    assert code == 0 and "trade-off" in out and png.stat().st_size > 1000
    code, out, _ = run(
        capsys,
        "invert",
        "--fx",
        "45.4",
        "--fy",
        "45.4",
        "--draws",
        "5000",
        "--quiet",
        "--json",
        "--seed",
        "1",
    )
    data = json.loads(out)
    assert data["n_draws"] == 5000 and data["chi2_min"] < 1
    code, out, _ = run(capsys, "ground", "--E", "2e7", "--nu", "0.22", "--json")
    g = json.loads(out)
    assert g["kh_over_c_rad_m2"] == pytest.approx(1548, abs=1)
    code, out, _ = run(capsys, "ground", "--rho", "1300", "--v-p-modulus", "110", "--json")
    assert json.loads(out)["E_pa"] == pytest.approx(13.8e6, rel=0.01)
    code, _, err = run(capsys, "ground", "--nu", "0.2")
    assert code == 2 and "--E" in err
    code, _, err = run(capsys, "invert", "--fx", "45", "--fy", "45", "--sigma", "-1")
    assert code == 2 and "sigma" in err


def test_synth_noise_and_resonance_commands(capsys, tmp_path):
    code, out, _ = run(
        capsys,
        "synth-noise",
        "--preset",
        "fig14",
        "--hours",
        "0.25",
        "--rotate",
        "10",
        "--seed",
        "1",
        "-o",
        str(tmp_path),
    )
    assert code == 0 and (tmp_path / "LVL.mseed").exists()
    png = tmp_path / "tf.png"
    code, out, _ = run(
        capsys,
        "resonance",
        str(tmp_path / "LVL.mseed"),
        "--reference",
        str(tmp_path / "REF.mseed"),
        "--window",
        "300",
        "--json",
        "--plot",
        str(png),
        "--quiet",
    )
    data = json.loads(out)
    assert code == 0 and data["rotation_deg"] == pytest.approx(10.0, abs=1.0)
    model = eigenmodes(get_preset("fig14").config).horizontal_frequencies_hz
    assert data["picks"]["freq_hz"] == pytest.approx(model, abs=0.3)
    assert len(data["track"]["start_times"]) == 3 and png.stat().st_size > 1000
    assert (tmp_path / "tf_track.png").stat().st_size > 1000
    psd_png = tmp_path / "psd.png"
    code, out, _ = run(
        capsys, "resonance", str(tmp_path / "LVL.mseed"), "--window", "0", "--plot", str(psd_png)
    )
    assert code == 0 and "psd" in out and psd_png.stat().st_size > 1000
    code, _, err = run(capsys, "resonance", str(tmp_path / "nothing.mseed"))
    assert code == 2 and "cannot read" in err


def test_resonance_from_an_sds_archive(capsys, tmp_path):
    """Records written into an SDS tree (ROOT/YEAR/NET/STA/CHA.D/NET.STA.LOC.CHA.D.YEAR.DOY)
    are read back through ObsPy's SDS client."""
    from seislvl.records import synthetic_lab_record

    rec = synthetic_lab_record(get_preset("fig14").config, hours=0.25, seed=3)
    for st in (rec.test, rec.reference):
        for tr in st:
            s = tr.stats
            d = tmp_path / f"{s.starttime.year}" / s.network / s.station / f"{s.channel}.D"
            d.mkdir(parents=True, exist_ok=True)
            name = f"{tr.id}.D.{s.starttime.year}.{s.starttime.julday:03d}"
            tr.write(str(d / name), format="MSEED", encoding="FLOAT64")
    code, out, err = run(
        capsys,
        "resonance",
        "XX.LVL.00.HH?",
        "--reference",
        "XX.REF.00.HH?",
        "--sds",
        str(tmp_path),
        "--start",
        "2018-01-01T00:00:00",
        "--end",
        "2018-01-01T00:15:00",
        "--window",
        "0",
        "--json",
    )
    assert code == 0, err
    model = eigenmodes(get_preset("fig14").config).horizontal_frequencies_hz
    assert json.loads(out)["picks"]["freq_hz"] == pytest.approx(model, abs=0.3)
    code, _, err = run(capsys, "resonance", "XX.LVL.00.HH?", "--sds", str(tmp_path))
    assert code == 2 and "--start" in err


def test_hp3_rotation_and_calibration_commands(capsys, tmp_path):
    code, out, _ = run(capsys, "hp3", "--distance", "50", "--seed", "2", "-o", str(tmp_path))
    assert code == 0 and (tmp_path / "hp3.json").exists()
    png = tmp_path / "rot.png"
    code, out, _ = run(
        capsys, "rotation", str(tmp_path), "--band", "10", "20", "--json", "--plot", str(png)
    )
    data = json.loads(out)
    assert code == 0 and data["feet"]["c_m_s"] == pytest.approx(150, rel=0.03)
    assert png.stat().st_size > 1000
    code, out, _ = run(
        capsys, "calibration", "--draws", "5", "--json", "--plot", str(tmp_path / "cal.png")
    )
    assert code == 0 and "largest_error_sources" in json.loads(out)
    code, _, err = run(capsys, "rotation", str(tmp_path / "missing"))
    assert code == 2 and "HP3 record" in err


def test_tilt_rejects_millimetres(capsys):
    code, out, err = run(capsys, "tilt", "75.5", "125.7", "125.7")
    assert code == 2 and out == ""
    assert "leg_lengths_m[0]" in err and "0.0755 to 0.1345 m" in err and "millimetres" in err
    assert len(err.strip().splitlines()) == 1


def test_real_vbb_record_gives_a_statement_not_picks(
    capsys, tmp_path, vbb_record_path, vbb_inventory_path
):
    """The 10 sps S0173a record: raw U/V/W need the inventory; rotated, the model's
    resonances (45 Hz) are far above its 5 Hz Nyquist frequency: no picks, exit 2, with the
    reason; the PSD plot is in m/s and marks the resonances as out of band."""
    rec, inv = str(vbb_record_path), str(vbb_inventory_path)
    code, _, err = run(capsys, "resonance", rec)
    assert code == 2 and "--inventory" in err
    png = tmp_path / "psd.png"
    code, out, err = run(
        capsys, "resonance", rec, "--inventory", inv, "--band", "1", "4", "--plot", str(png)
    )
    assert code == 2 and "cannot be in this record" in err and "Nyquist" in err
    assert "resonance " not in out and "rotated to Z/N/E" in out
    assert png.stat().st_size > 1000
    code, out, _ = run(capsys, "resonance", rec, "--inventory", inv, "--json")
    data = json.loads(out)
    assert code == 2 and data["picks"] is None and data["units"] == "m/s"
    assert data["band_check"]["nyquist_hz"] == 5.0 and not data["band_check"]["can_pick"]
    # forced: the band-edge pick is flagged, and the forced inversion says what it overrode
    code, out, err = run(
        capsys, "resonance", rec, "--inventory", inv, "--band", "1", "4", "--force",
        "--window", "0", "--invert", "--draws", "1000", "--quiet",
    )  # fmt: skip
    assert code == 0 and "FLAGGED: band edge" in out
    assert "forced (--force) despite: flagged picks" in out and "cannot be in this record" in out


def test_invert_refuses_flagged_picks_unless_forced(capsys, tmp_path):
    assert main(["synth-noise", "--preset", "fig14", "--hours", "0.1", "-o", str(tmp_path)]) == 0
    capsys.readouterr()
    args = ["resonance", str(tmp_path / "LVL.mseed"), "--window", "0", "--preset", "fig14",
            "--band", "20", "29", "--invert", "--draws", "2000", "--quiet", "--json"]  # fmt: skip
    code, out, err = run(capsys, *args)
    data = json.loads(out)
    assert code == 2 and "refused" in data["inversion"] and "flagged picks" in err
    assert data["picks"]["flagged"] and any(data["picks"]["flags"])  # a band cutting a peak
    code, out, _ = run(capsys, *args, "--force")
    data = json.loads(out)
    assert code == 0 and data["inversion"]["forced_despite"]
    code, out, _ = run(capsys, *args[:6], "--invert", "--draws", "2000", "--quiet", "--json")
    data = json.loads(out)
    assert code == 0 and not data["picks"]["flagged"] and "chi2_min" in data["inversion"]


def test_rotation_with_the_real_vbb_orientations(capsys, tmp_path, vbb_inventory_path):
    """`rotation --inventory` inverts Eq. 22 with the InSight U/V/W azimuths and dips (found
    by name in --data) and says so; the phase velocity is recovered as with the default
    layout (within 2 %).  Both are 12 % below the true 150 m/s at 10-20 Hz on the default
    ground: the LVL's rocking modes (42-45 Hz at kv_g = 1e6 N/m) make the platform rotate
    more than the ground, and the assumed layout resolves the transverse rotation with a
    lever arm of 2.4 mm (README, rotational seismology)."""
    assert main(["hp3", "--distance", "50", "--seed", "2", "-o", str(tmp_path)]) == 0
    capsys.readouterr()
    code, out, _ = run(
        capsys, "rotation", str(tmp_path), "--band", "10", "20", "--json", "--inventory",
        vbb_inventory_path.name, "--data", str(vbb_inventory_path.parent),
    )  # fmt: skip
    data = json.loads(out)
    assert code == 0 and "XB.ELYSE.03.BH_inventory.xml" in data["sensor_orientation"]
    code, out, _ = run(capsys, "rotation", str(tmp_path), "--band", "10", "20", "--json")
    default = json.loads(out)["sensors"]["c_m_s"]
    assert data["sensors"]["c_m_s"] == pytest.approx(default, rel=0.02)
    assert 0.8 * 150 < default < 1.05 * 150
    code, _, err = run(capsys, "rotation", str(tmp_path), "--inventory", str(tmp_path / "no.xml"))
    assert code == 2 and "--inventory" in err


def test_layout_command_and_layout_files(capsys, tmp_path):
    """`seislvl layout -o FILE` writes the layout with every source; --layout takes it back
    in tf, rotation and calibration, whose outputs then carry the lever arms and cond(T); a
    broken layout file is one line and exit 2."""
    lay = tmp_path / "lay.toml"
    code, out, _ = run(capsys, "layout", "-o", str(lay))
    assert code == 0 and lay.exists() and "lever arm about X" in out and "assumptions" in out
    import tomllib

    import tomli_w

    data = tomllib.loads(lay.read_text())
    for t in data["sensor"]:
        if t["name"].startswith("VBB"):
            t["position_m"][2] = 0.05  # the VBB proof masses 5 cm above the CoG
    text = tomli_w.dumps(data)
    code, out, _ = run(capsys, "tf", "--output", "sensors", "--n", "5", "--layout", str(lay))
    assert code == 0 and "SP1" in out
    code, out, _ = run(capsys, "calibration", "--draws", "4", "--layout", str(lay), "--json")
    data = json.loads(out)
    assert code == 0 and data["inversion"]["lever_arm_mm"][1] == pytest.approx(2.41, abs=0.05)
    moved = tmp_path / "moved.toml"
    moved.write_text(text)
    code, out, _ = run(capsys, "layout", "--layout", str(moved), "--json")
    assert code == 0 and json.loads(out)["inversion"]["lever_arm_mm"][1] > 20
    bad = tmp_path / "bad.toml"
    bad.write_text(lay.read_text().replace('name = "SP1"', "name = 3"))
    code, _, err = run(capsys, "rotation", str(tmp_path), "--layout", str(bad))
    assert code == 2 and "name" in err and len(err.strip().splitlines()) == 1


def test_rotation_on_a_six_channel_record(capsys, tmp_path):
    """`seislvl hp3` also writes the six sensor outputs as MiniSEED; `seislvl rotation` on
    that file inverts Eq. 22, gives the same phase velocity as the modelled path and writes
    the rotation rates as ?J? channels."""
    import obspy

    assert main(["hp3", "--seed", "1", "-o", str(tmp_path)]) == 0
    capsys.readouterr()
    code, out, _ = run(capsys, "rotation", str(tmp_path), "--band", "10", "20", "--json")
    modelled = json.loads(out)["sensors"]["c_m_s"]
    modelled_ground = json.loads(out)["ground"]["c_m_s"]
    rot = tmp_path / "rot.mseed"
    code, out, _ = run(
        capsys, "rotation", str(tmp_path / "six_sensors.mseed"), "--band", "10", "20",
        "--json", "-o", str(rot),
    )  # fmt: skip
    data = json.loads(out)
    assert code == 0 and data["sensors"]["c_m_s"] == pytest.approx(modelled, rel=1e-6)
    assert [t.stats.channel for t in obspy.read(str(rot))] == ["HJ1", "HJ2", "HJZ"]
    assert data["ground"]["c_m_s"] == pytest.approx(modelled_ground, rel=1e-6)
    assert data["frame_written"] == "platform"
    # --frame ground writes the ground's rotation, which differs from the platform's by the
    # LVL response (the record holds the 42 Hz rocking modes)
    grot = tmp_path / "grot.mseed"
    code, out, _ = run(
        capsys, "rotation", str(tmp_path / "six_sensors.mseed"), "-o", str(grot),
        "--frame", "ground", "--json",
    )  # fmt: skip
    assert code == 0 and json.loads(out)["frame_written"] == "ground"
    g = obspy.read(str(grot)).select(channel="HJ2")[0].data
    p = obspy.read(str(rot)).select(channel="HJ2")[0].data
    assert 0.05 < np.sqrt(np.mean((g - p) ** 2) / np.mean(p**2)) < 3
    st = obspy.read(str(tmp_path / "six_sensors.mseed"))
    st[0].stats.sampling_rate = 50.0
    st.write(str(tmp_path / "bad.mseed"), format="MSEED")
    code, _, err = run(capsys, "rotation", str(tmp_path / "bad.mseed"))
    assert code == 2 and "sampling_rate" in err


# --- reliability: one error boundary, checked inputs, atomic outputs ---------------------


def _one_error_line(code, out, err):
    lines = err.splitlines()
    return code == 2 and len(lines) == 1 and lines[0].startswith("seislvl: error: ")


@pytest.mark.parametrize(
    "exc",
    [
        OSError(30, "Read-only file system", "x.png"),
        OSError(28, "No space left on device"),
        UnicodeDecodeError("utf-8", b"\xff", 0, 1, "invalid start byte"),
        np.linalg.LinAlgError("Eigenvalues did not converge"),
        MemoryError("Unable to allocate 15.6 GiB"),
        ValueError("Format 'xyz' is not supported"),
        FloatingPointError("overflow"),
    ],
)
def test_error_boundary_gives_one_line(capsys, monkeypatch, exc):
    def fail(*args, **kwargs):
        import warnings

        warnings.warn("overflow encountered in multiply", RuntimeWarning, stacklevel=1)
        raise exc

    monkeypatch.setattr("seislvl.cli.commands.eigenmodes", fail)
    code, out, err = run(capsys, "modes")
    assert _one_error_line(code, out, err), err  # the warning is not shown on exit 2
    assert "Traceback" not in err and "RuntimeWarning" not in err


def test_warnings_are_shown_when_the_command_succeeds(capsys, monkeypatch):
    import warnings

    real = eigenmodes

    def noisy(*args, **kwargs):
        warnings.warn("a warning on the way", UserWarning, stacklevel=1)
        return real(*args, **kwargs)

    monkeypatch.setattr("seislvl.cli.commands.eigenmodes", noisy)
    code, out, err = run(capsys, "modes", "--json")
    assert code == 0 and json.loads(out) and "a warning on the way" in err


def test_json_has_no_nan_or_inf(capsys):
    from seislvl.cli.commands import _print_json

    _print_json({"a": [1.0, float("nan"), np.float64("inf")], "b": {"c": -np.inf}, "d": 2})
    out = capsys.readouterr().out
    data = json.loads(out, parse_constant=lambda c: pytest.fail(f"{c} in JSON"))
    assert data["a"] == [1.0, None, None] and data["b"]["c"] is None and data["d"] == 2
    assert data["null_values"] == {
        "a": "written as null: 1 NaN, 1 inf",
        "b.c": "written as null: 1 -inf",
    }


def test_csv_written_whole_or_not_at_all(capsys, tmp_path, monkeypatch):
    """A full disk half-way through the CSV: one line, the previous file intact, no
    temporary file left."""
    import errno

    csv = tmp_path / "t.csv"
    csv.write_text("previous\n")

    def half_write(fname, *args, **kwargs):
        with open(fname, "w") as fh:
            fh.write("freq_hz,gain\n1,")
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(np, "savetxt", half_write)
    code, out, err = run(capsys, "tf", "--n", "5", "--csv", str(csv))
    assert _one_error_line(code, out, err) and "--csv" in err and "No space left" in err
    assert csv.read_text() == "previous\n" and sorted(os.listdir(tmp_path)) == ["t.csv"]
    monkeypatch.undo()
    code, _, _ = run(capsys, "tf", "--n", "5", "--csv", str(csv))
    assert code == 0 and csv.read_text().startswith("freq_hz,")
    assert sorted(os.listdir(tmp_path)) == ["t.csv"]


@pytest.mark.parametrize("bad", ["", "DIR", "x.xyz", "x.", "missing/x.png", "FILE/x.png"])
def test_plot_paths_refused_before_computing(capsys, tmp_path, monkeypatch, bad):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "DIR").mkdir()
    (tmp_path / "FILE").write_text("x")
    called = []
    monkeypatch.setattr(
        "seislvl.frequency.transfer.frequency_response", lambda *a, **k: called.append(1)
    )
    code, out, err = run(capsys, "tf", "--plot", bad)
    assert _one_error_line(code, out, err) and "--plot" in err and not called
    assert sorted(os.listdir(tmp_path)) == ["DIR", "FILE"]


def test_plot_without_extension_is_png(capsys, tmp_path):
    code, _, _ = run(capsys, "tf", "--n", "5", "--plot", str(tmp_path / "fig"))
    assert code == 0 and os.listdir(tmp_path) == ["fig.png"]
    assert (tmp_path / "fig.png").read_bytes()[:4] == b"\x89PNG"


def test_config_output_is_atomic_and_checked(capsys, tmp_path):
    target = tmp_path / "c.toml"
    code, out, err = run(capsys, "config", "-o", str(target), "--set", "q=0.5")
    assert _one_error_line(code, out, err) and "q: invalid value 0.5" in err
    assert not target.exists()
    code, out, err = run(capsys, "config", "-o", str(tmp_path))
    assert _one_error_line(code, out, err) and "existing folder" in err
    code, _, _ = run(capsys, "config", "-o", str(target))
    assert code == 0 and load_config(target) == get_preset("fig13").config
    assert os.listdir(tmp_path) == ["c.toml"]
    assert oct(target.stat().st_mode & 0o777) != "0o600"  # not the temporary file's mode


def test_synth_noise_folder_is_written_whole(capsys, tmp_path, monkeypatch):
    """A failure after the first MiniSEED file: nothing appears in the output folder (other
    files there are kept)."""
    import seislvl.records.synthetic as synthetic

    out_dir = tmp_path / "rec"
    out_dir.mkdir()
    (out_dir / "notes.txt").write_text("mine\n")
    real = synthetic.lab_record_blocks

    def fail_half_way(*args, **kwargs):
        blocks = real(*args, **kwargs)
        yield next(blocks)  # one block written, then the disk fills
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(synthetic, "lab_record_blocks", fail_half_way)
    code, out, err = run(
        capsys, "synth-noise", "--hours", "0.02", "-o", str(out_dir), "--seed", "1"
    )
    assert _one_error_line(code, out, err) and "No space left" in err
    assert os.listdir(out_dir) == ["notes.txt"]
    monkeypatch.setattr(synthetic, "lab_record_blocks", real)
    code, out, _ = run(capsys, "synth-noise", "--hours", "0.01", "-o", str(out_dir))
    assert code == 0 and sorted(os.listdir(out_dir)) == ["LVL.mseed", "REF.mseed", "notes.txt"]
    assert str(out_dir / "LVL.mseed") in out


def test_report_is_written_whole_or_not_at_all(capsys, tmp_path, monkeypatch):
    import seislvl.report.build as report
    from seislvl.errors import SolverError

    out_dir = tmp_path / "rep"

    def failing(rep, quick, data_dir):
        (rep.out_dir / "fig.png").write_bytes(b"half")
        raise SolverError("section failed")

    def quick_build(rep, quick, data_dir):
        rep.results["quick"] = quick
        rep.write()
        return rep

    monkeypatch.setattr(report, "_build", failing)
    code, out, err = run(capsys, "reproduce", "-o", str(out_dir))
    assert _one_error_line(code, out, err) and not out_dir.exists()
    assert os.listdir(tmp_path) == []
    monkeypatch.setattr(report, "_build", quick_build)
    code, out, _ = run(capsys, "reproduce", "-o", str(out_dir), "--quick")
    assert code == 0 and sorted(os.listdir(out_dir)) == ["index.html", "results.json"]
    assert str(out_dir / "index.html") in out
    before = (out_dir / "results.json").read_text()
    monkeypatch.setattr(report, "_build", failing)
    code, _, _ = run(capsys, "reproduce", "-o", str(out_dir))
    assert code == 2 and (out_dir / "results.json").read_text() == before
    assert sorted(os.listdir(tmp_path)) == ["rep"]  # no temporary sibling left
    other = tmp_path / "mine"
    other.mkdir()
    (other / "thesis.tex").write_text("keep me\n")
    code, out, err = run(capsys, "reproduce", "-o", str(other))
    assert _one_error_line(code, out, err) and "previous report" in err
    assert os.listdir(other) == ["thesis.tex"]


def test_invert_directions_reach_the_inversion(capsys):
    """--directions add the azimuth misfit: the accepted set changes (shared ground with the
    unequal legs of Fig. 14, and per foot); --sigma-dir alone is refused."""
    base = ["invert", "--preset", "fig14", "--fx", "26", "--fy", "30", "--draws", "20000"]
    base += ["--quiet", "--json"]

    def accepted(*extra):
        code, out, err = run(capsys, *base, *extra)
        assert code == 0, err
        return json.loads(out)

    plain = accepted()
    far = accepted("--directions", "130", "40")
    assert "directions_deg" not in plain and far["directions_deg"] == [130.0, 40.0]
    assert far["n_accepted"] != plain["n_accepted"] and far["chi2_min"] > plain["chi2_min"]
    assert accepted("--directions", "130", "40", "--sigma-dir", "20") != far
    foot = accepted("--per-foot")
    foot_dir = accepted("--per-foot", "--directions", "0", "90")
    assert foot_dir["best"] != foot["best"] and foot_dir["n_accepted"] != foot["n_accepted"]
    code, out, err = run(capsys, *base, "--sigma-dir", "3")
    assert _one_error_line(code, out, err) and "--sigma-dir" in err and "--directions" in err
    code, out, err = run(capsys, *base, "--method", "mcmc", "--directions", "0", "90")
    assert _one_error_line(code, out, err) and "--directions" in err


@pytest.mark.parametrize("command", ["invert", "synth-noise", "hp3", "calibration"])
def test_seed_help_gives_the_default(capsys, command):
    with pytest.raises(SystemExit):
        main([command, "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "--seed" in out and "default 0" in out and ">= 0" in out


def test_read_only_folder_refused_before_computing(capsys, tmp_path, monkeypatch):
    """A folder the user may not write to is refused before any computing.  Root may write
    anywhere (CI runs as root), so the permission is taken away through os.access, which is
    what the check asks."""
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    real_access = os.access

    def access(path, mode, *a, **k):
        if Path(path) == ro and mode & os.W_OK:
            return False
        return real_access(path, mode, *a, **k)

    monkeypatch.setattr(os, "access", access)
    try:
        code, out, err = run(capsys, "tf", "--csv", str(ro / "t.csv"))
        assert _one_error_line(code, out, err) and "not writable" in err
        assert not list(ro.iterdir())
    finally:
        ro.chmod(0o700)


def test_resonance_reads_a_long_record_window_by_window(capsys, tmp_path):
    """A test and a reference file longer than --window are read window by window from disk
    (bounded memory); a gap in one window flags that window only and the run goes on."""
    import obspy

    assert main(["synth-noise", "--preset", "fig13", "--hours", "0.5", "-o", str(tmp_path)]) == 0
    capsys.readouterr()
    st = obspy.read(str(tmp_path / "LVL.mseed"))
    t0 = st[0].stats.starttime
    (st.slice(t0, t0 + 700) + st.slice(t0 + 710, t0 + 1800)).write(
        str(tmp_path / "GAP.mseed"), format="MSEED", encoding="FLOAT64"
    )
    code, out, err = run(
        capsys, "resonance", str(tmp_path / "GAP.mseed"), "--reference",
        str(tmp_path / "REF.mseed"), "--window", "300", "--json", "--quiet",
    )  # fmt: skip
    data = json.loads(out)
    assert code == 0, err
    assert data["read"].startswith("window by window")
    assert data["picks"]["reliable"] and len(data["track"]["flags"]) == 6
    assert "gap" in data["track"]["flags"][2] and data["track"]["freq_hz"][2] == [None, None]
    model = eigenmodes(get_preset("fig13").config).horizontal_frequencies_hz
    assert data["picks"]["freq_hz"] == pytest.approx(model, abs=0.15)


def test_bare_command_prints_the_usage(capsys):
    """Bare `seislvl` prints the usage with every command, and one error line (exit 2)."""
    code = main([])
    cap = capsys.readouterr()
    assert code == 2 and len(cap.err.splitlines()) == 1 and "a command is required" in cap.err
    assert "usage: seislvl" in cap.out and "reproduce" in cap.out and "resonance" in cap.out
