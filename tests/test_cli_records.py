"""Command line on records: synthetic lab records, resonance picking and tracking (files, SDS,
window by window, the real VBB record), HP3 wavefields, rotation and calibration."""

import json

import numpy as np
import pytest

from seislvl.cli import main
from seislvl.model import eigenmodes, get_preset


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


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
    assert code == 2 and "nothing.mseed" in err and "an existing file" in err
    (tmp_path / "garbage.mseed").write_bytes(b"not a record")
    code, _, err = run(capsys, "resonance", str(tmp_path / "garbage.mseed"))
    assert code == 2 and "garbage.mseed" in err and "a file ObsPy reads" in err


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
    line = next(x for x in out.splitlines() if x.startswith("inversion (Sect. 5.1"))
    assert "draws accepted" in line and "{" not in line  # a sentence, not a dict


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
    assert data["frame_written"] == "ground"  # the default
    # --frame platform writes the platform's rotation, which differs from the ground's by
    # the LVL response (the record holds the 42 Hz rocking modes)
    prot = tmp_path / "prot.mseed"
    code, out, _ = run(
        capsys, "rotation", str(tmp_path / "six_sensors.mseed"), "-o", str(prot),
        "--frame", "platform", "--json",
    )  # fmt: skip
    assert code == 0 and json.loads(out)["frame_written"] == "platform"
    g = obspy.read(str(rot)).select(channel="HJ2")[0].data
    p = obspy.read(str(prot)).select(channel="HJ2")[0].data
    assert 0.05 < np.sqrt(np.mean((g - p) ** 2) / np.mean(p**2)) < 3
    st = obspy.read(str(tmp_path / "six_sensors.mseed"))
    st[0].stats.sampling_rate = 50.0
    st.write(str(tmp_path / "bad.mseed"), format="MSEED")
    code, _, err = run(capsys, "rotation", str(tmp_path / "bad.mseed"))
    assert code == 2 and "sampling_rate" in err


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


def test_rotation_takes_the_source_azimuth_from_hp3_json(capsys, tmp_path):
    """A six-channel record written by ``seislvl hp3 --source-azimuth 90`` is analysed with that
    source (from the hp3.json beside it), not the Fig. 24 default: the ground-frame phase
    velocity is a phase velocity (positive, flagged reliable); ``--source-azimuth`` wins."""
    from seislvl.cli import main

    assert main(["hp3", "--source-azimuth", "90", "-o", str(tmp_path)]) == 0
    capsys.readouterr()
    rec = str(tmp_path / "six_sensors.mseed")
    assert main(["rotation", rec, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["source_azimuth_deg"] == 90.0 and d["source_azimuth_from"].endswith("hp3.json")
    assert d["ground"]["reliable"] and 140 < d["ground"]["c_m_s"] < 165
    assert main(["rotation", rec, "--json", "--source-azimuth", "180"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["source_azimuth_from"] == "--source-azimuth" and not d["sensors"]["reliable"]
