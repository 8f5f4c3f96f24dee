"""Command line: output formats and one-line errors with exit code 2."""

import json
import subprocess
import sys

import numpy as np
import pytest

from seislvl.cli import main
from seislvl.model import PRESETS, load_config
from seislvl.report.published import paper_value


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
    assert len(lines) == 1 + 21 + 1 + 2  # header, modes, legend, the pair's two margins
    starred = [line for line in lines[1:22] if line.endswith("*")]
    assert len(starred) == 2 and all("platform horizontal translation" in x for x in starred)
    assert lines[-2].startswith("mode 3 at 45.17 Hz: no other mode has a tenth of its share")


def test_modes_names_the_translation_not_the_tie_break(capsys):
    """fig14 with the CoG 6 mm up: across the first resonance's azimuth mode 2 (33.01 Hz,
    rocking, cross-axis share 0.30) and mode 3 (34.14 Hz, translation, share 0.54) compete;
    the nearest-frequency tie-break took mode 2.  Gated by share and chosen by peak, the pair
    is modes 1 and 3, and it is flagged ambiguous: the yaw mode 5 reaches 0.53 of mode 1's
    share and 0.85 of its peak along its azimuth, a third resonance."""
    code, out, _ = run(capsys, "modes", "--preset", "fig14", "--set", "cg_height_m=0.006")
    assert code == 0
    rows = out.splitlines()[1:22]
    assert [r.split()[0] for r in rows if r.endswith(" *")] == ["1", "3"]
    assert [r.split()[0] for r in rows if r.endswith(" +")] == ["5"]
    assert "34.14  platform horizontal translation" in rows[2]
    assert "ambiguous: mode 5 reaches 0.528" in out
    code, out, _ = run(capsys, "modes", "--preset", "fig14", "--set", "cg_height_m=0.006", "--json")
    pair = json.loads(out)["horizontal_resonances"]
    assert pair["indices"] == [0, 2] and pair["ambiguous"] and pair["extra"] == [4]
    assert pair["margin"][0] == pytest.approx([0.527, 0.849], abs=0.005)
    assert pair["runner_up"] == [4, 1] and not pair["degenerate"]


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
        [sys.executable, "-m", "seislvl.cli", "modes", "--set", "q=0"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2 and "q: invalid value 0.0" in proc.stderr


def test_tf_summary_json_csv_and_plot(capsys, tmp_path):
    code, out, _ = run(capsys, "tf", "--preset", "fig13", "--n", "2000")
    assert code == 0 and "platform x" in out and "45." in out
    code, out, _ = run(capsys, "tf", "--response", "SP1", "--n", "5", "--json")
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
        (["tf", "--response", "nowhere"], "--response"),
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
        "mc",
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
        "mc",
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
    assert paper_value("poulos_davis.ratio").agrees(g["kh_over_c_rad_m2"])  # Sect. 5.1.1
    code, out, _ = run(capsys, "ground", "--rho", "1300", "--v-p-modulus", "110", "--json")
    e_paper = paper_value("poulos_davis.youngs_modulus")  # 13.8-35.3 MPa, lower end
    assert abs(json.loads(out)["E_pa"] / 1e6 - e_paper.value[0]) <= e_paper.tolerance[0]
    code, _, err = run(capsys, "ground", "--nu", "0.2")
    assert code == 2 and "--E" in err
    code, _, err = run(capsys, "invert", "mc", "--fx", "45", "--fy", "45", "--sigma", "-1")
    assert code == 2 and "sigma" in err


def test_tilt_rejects_millimetres(capsys):
    code, out, err = run(capsys, "tilt", "75.5", "125.7", "125.7")
    assert code == 2 and out == ""
    assert "leg_lengths_m[0]" in err and "0.0755 to 0.1345 m" in err and "millimetres" in err
    assert len(err.strip().splitlines()) == 1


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
    code, out, _ = run(capsys, "tf", "--response", "sensors", "--n", "5", "--layout", str(lay))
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


def test_bare_command_prints_the_usage(capsys):
    """Bare `seislvl` prints the usage with every command, and one error line (exit 2)."""
    code = main([])
    cap = capsys.readouterr()
    assert code == 2 and len(cap.err.splitlines()) == 1 and "a command is required" in cap.err
    assert "usage: seislvl" in cap.out and "reproduce" in cap.out and "resonance" in cap.out


def test_response_fit_option(capsys, tmp_path, vbb_inventory_path):
    """fig14 on BHV: the default refits the zeros (the state space is 5.2 % off) and writes
    the file; --fit state-space refuses it and names --fit refit as the remedy."""
    import json

    base = ["response", "--inventory", str(vbb_inventory_path), "--channel", "XB.ELYSE.03.BHV"]
    base += ["--preset", "fig14"]
    code, out, _ = run(capsys, *base, "--json", "-o", str(tmp_path / "a.xml"))
    data = json.loads(out)
    assert code == 0 and data["refit"] == "used" and data["verification"]["ok"]
    assert data["fit"].startswith("zeros and gain fitted") and (tmp_path / "a.xml").exists()
    code, _, err = run(capsys, *base, "--fit", "state-space", "-o", str(tmp_path / "b.xml"))
    assert code == 2 and "--fit refit" in err and not (tmp_path / "b.xml").exists()
    code, _, err = run(capsys, *base, "--fit", "vector", "-o", str(tmp_path / "c.xml"))
    assert code == 2 and "--fit" in err


def test_every_null_of_modes_json_is_explained(capsys):
    """For every preset, each field of ``modes --json`` that holds a null is named in
    ``null_values`` with what the null means."""
    import json

    from seislvl.model import PRESETS

    for name in PRESETS:
        code, out, _ = run(capsys, "modes", "--preset", name, "--json")
        d = json.loads(out)
        nulls = {k for k, v in d.items() if isinstance(v, list) and None in v}
        pair = d["horizontal_resonances"]
        for k in ("margin", "runner_up"):
            if "null" in json.dumps(pair[k]):
                nulls.add(f"horizontal_resonances.{k}")
        assert code == 0 and nulls and nulls <= set(d["null_values"]), name
        assert "horizontal platform motion" in d["null_values"]["horizontal_direction_deg"]
