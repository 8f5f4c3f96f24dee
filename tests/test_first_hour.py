"""What a new user meets first: messages that point the right way, warnings where a result
cannot hold what it should, and texts that say n/a instead of NaN (issue of the first hour)."""

import json
import warnings

import matplotlib.pyplot as plt
import numpy as np
import obspy
import pytest

from seislvl.cli import main
from seislvl.errors import ConfigError, DataError
from seislvl.model import get_preset
from seislvl.records import ResonanceTrack, synthetic_lab_record, warn_above_nyquist


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_a_value_not_given_is_missing_not_invalid():
    assert str(ConfigError("--preset", None, "a preset name")) == (
        "--preset: missing; required: a preset name"
    )
    assert "invalid value 3" in str(DataError("x", 3, "4"))


def test_a_missing_record_of_the_user_is_named_as_such(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(capsys, "resonance", "nofile.mseed")
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "nofile.mseed: invalid value 'no such file'" in err and str(tmp_path) in err
    assert "fetch" not in err


def test_tilt_asks_for_three_lengths(capsys):
    for argv in (("tilt", "0.08", "0.09"), ("tilt",)):
        code, _, err = run(capsys, *argv)
        assert code == 2 and "L: invalid value" in err and "three leg lengths [m]" in err
    code, out, _ = run(capsys, "tilt", "0.08", "0.09", "0.1")
    assert code == 0 and "tilt X" in out


def test_a_record_sampled_below_the_resonances_warns(capsys, tmp_path):
    c = get_preset("fig13").config
    with pytest.warns(UserWarning, match="above the Nyquist frequency 25 Hz"):
        synthetic_lab_record(c, hours=0.01, fs_hz=50.0, seed=0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert warn_above_nyquist(c, 200.0) is None
    code, _, err = run(capsys, "synth-noise", "--fs", "50", "--hours", "0.01", "-o",
                         str(tmp_path / "rec"))  # fmt: skip
    assert code == 0 and "Nyquist frequency 25 Hz" in err


def test_an_offline_machine_blames_the_network_not_the_name(monkeypatch):
    import obspy.clients.fdsn
    from obspy.clients.fdsn.header import FDSNNoServiceException

    from seislvl.response import fetch_inventory

    class Offline:
        def __init__(self, base_url, timeout):
            raise FDSNNoServiceException(f"No FDSN services could be discovered at {base_url}")

    monkeypatch.setattr(obspy.clients.fdsn, "Client", Offline)
    with pytest.raises(DataError, match=r"^network: .*no connection to IPGP"):
        fetch_inventory()

    class Unknown:
        def __init__(self, base_url, timeout):
            raise ValueError(f"The FDSN service shortcut `{base_url}` is unknown.")

    monkeypatch.setattr(obspy.clients.fdsn, "Client", Unknown)
    with pytest.raises(DataError, match=r"^FDSN data centre: invalid value 'NOPE'"):
        fetch_inventory(data_centre="NOPE")

    class Refused:
        def __init__(self, base_url, timeout):
            raise OSError("[Errno 111] Connection refused")

    monkeypatch.setattr(obspy.clients.fdsn, "Client", Refused)
    with pytest.raises(DataError, match=r"^network: "):
        fetch_inventory(data_centre="https://example.org")


def test_a_track_without_picks_says_so():
    t0 = obspy.UTCDateTime(2019, 1, 1)
    track = ResonanceTrack(
        start_times=(t0, t0 + 3600),
        freq_hz=np.full((2, 2), np.nan),
        direction_deg=np.full((2, 2), np.nan),
        method="psd",
        flags=("band edge", "band edge"),
    )
    assert "scatter n/a" in str(track) and "2 flagged, set to NaN" in str(track)
    ax = track.plot().ax
    assert any("no window could be picked" in t.get_text() for t in ax.texts)
    plt.close(ax.figure)


def test_the_inversion_names_the_geometry_it_used(capsys, tmp_path):
    rec = synthetic_lab_record(get_preset("fig13").config, hours=0.1, seed=3)
    paths = rec.write(tmp_path)
    code, out, _ = run(capsys, "resonance", str(paths[0]), "--reference", str(paths[1]),
                       "--window", "0", "--invert", "--draws", "2000", "--json")  # fmt: skip
    d = json.loads(out)
    assert code in (0, 2) and "inversion" in d
    assert d["inversion"]["model"].startswith("preset fig13 (the default: --preset or --config")


def test_every_command_with_a_layout_takes_the_inventory_orientations(capsys):
    from seislvl.cli.app import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    for name in ("tf", "hp3", "layout", "calibration", "rotation"):
        options = {o for a in sub.choices[name]._actions for o in a.option_strings}
        assert {"--layout", "--inventory", "--x-azimuth"} <= options, name


def test_tf_with_the_inventory_is_the_exported_stages_model(capsys):
    """``tf --response "VBB U" --inventory`` is the model the BHU stage is verified against:
    the same sensor axis (the inventory's azimuth and dip), to the VBB gravity-tilt term the
    stage leaves out (below 1e-4 of the output from 1 Hz); without ``--inventory`` the
    layout's own axis differs by far more."""
    from conftest import insight_path

    from seislvl.response import channel_lvl_response, lvl_channel_export, read_channel_response

    xml = insight_path("vbb_inventory")
    code, out, _ = run(capsys, "tf", "--response", "VBB U", "--n", "50", "--fmin", "1",
                       "--fmax", "60", "--inventory", str(xml), "--json")  # fmt: skip
    assert code == 0
    d = json.loads(out)
    cr = read_channel_response(xml, "XB.ELYSE.03.BHU")
    export = lvl_channel_export(get_preset("fig13").config, cr)
    f = np.array(d["freq_hz"])
    along = channel_lvl_response(
        get_preset("fig13").config, f, sensor="VBB U", layout=export.layout
    )
    axis = np.array(export.layout.sensor("VBB U").axis)
    h = np.array(d["gain"])[0] * np.exp(1j * np.radians(np.array(d["phase_deg"])[0]))  # (3, n)
    np.testing.assert_allclose(axis @ h, along, rtol=1e-4)
    code, out, _ = run(capsys, "tf", "--response", "VBB U", "--n", "50", "--fmin", "1",
                       "--fmax", "60", "--json")  # fmt: skip
    d0 = json.loads(out)
    h0 = np.array(d0["gain"])[0] * np.exp(1j * np.radians(np.array(d0["phase_deg"])[0]))
    assert np.max(np.abs(axis @ h0 / along - 1)) > 0.01


def test_a_fifo_is_refused_not_waited_for(capsys, tmp_path):
    import os

    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)
    for argv in (("modes", "--config", str(fifo)),
                 ("tf", "--response", "sensors", "--layout", str(fifo), "--n", "3"),
                 ("resonance", str(fifo))):  # fmt: skip
        code, _, err = run(capsys, *argv)
        assert code == 2 and "a regular file (not a FIFO, device or folder)" in err, argv


def test_a_tracking_window_shorter_than_its_segments_is_refused(capsys, tmp_path):
    rec = synthetic_lab_record(get_preset("fig13").config, hours=0.05, seed=1)
    test, ref = rec.write(tmp_path)
    code, _, err = run(capsys, "resonance", str(test), "--reference", str(ref), "--window=0.001")
    assert code == 2 and "--window: invalid value 0.001" in err and ">= 90 s" in err
    from seislvl.records import track_resonances

    with pytest.raises(ConfigError, match="window_s"):
        track_resonances(rec.test, None, window_s=10.0, segment_s=20.0)


def test_the_calibration_shows_its_progress(capsys):
    from seislvl.rotation import calibration_monte_carlo, hp3_wavefield

    calibration_monte_carlo(get_preset("fig13").config, hp3_wavefield(seed=0), draws=2,
                            one_at_a_time_draws=1, progress=True)  # fmt: skip
    err = capsys.readouterr().err
    assert "calibration draws" in err and "11/11" in err  # 2 draws + 9 error sources alone


def test_a_channel_without_a_usable_response_is_refused_in_one_line(capsys, tmp_path):
    import copy

    from conftest import insight_path

    inv = obspy.read_inventory(str(insight_path("vbb_inventory")))
    none, empty = copy.deepcopy(inv), copy.deepcopy(inv)
    none[0][0][0].response = None
    empty[0][0][0].response.response_stages = []
    sid = f"XB.ELYSE.03.{inv[0][0][0].code}"
    text = insight_path("sp_resp").read_text()
    (tmp_path / "cut.resp").write_text(text[: len(text) // 3])
    for name, inventory, what in (("none.xml", none, "no response"),
                                  ("empty.xml", empty, "a response without stages")):  # fmt: skip
        inventory.write(str(tmp_path / name), format="STATIONXML")
        code, _, err = run(capsys, "response", "--inventory", str(tmp_path / name), "--channel",
                           sid, "-o", str(tmp_path / "o.xml"))  # fmt: skip
        assert code == 2 and f"{sid}: invalid value '{what}'" in err
        assert len(err.strip().splitlines()) == 1 and not (tmp_path / "o.xml").exists()
    code, _, err = run(capsys, "response", "--inventory", str(tmp_path / "cut.resp"), "--sensor",
                       "SP1", "-o", str(tmp_path / "o.xml"))  # fmt: skip
    assert code == 2 and "internal error" not in err and len(err.strip().splitlines()) == 1


def test_a_report_over_a_previous_one_keeps_the_users_files(tmp_path):
    from seislvl.report import reproduce

    out = tmp_path / "report"
    reproduce(out, quick=True, sections=["table1"], figure_workers=0)
    manifest = json.loads((out / ".seislvl-report.json").read_text())
    assert manifest["written"] == ["index.html", "results.json"]
    (out / "my_notes.txt").write_text("mine")
    with pytest.warns(UserWarning, match=r"kept 1 file\(s\) .* my_notes.txt"):
        reproduce(out, quick=True, sections=["table1"], figure_workers=0)
    assert (out / "my_notes.txt").read_text() == "mine"
    assert not list(tmp_path.glob(".report.*"))  # no temporary folder left beside it
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "data.csv").write_text("1")
    with pytest.raises(DataError, match="a new or empty folder, or a previous report"):
        reproduce(tmp_path / "other", quick=True, sections=["table1"], figure_workers=0)


def test_a_killed_runs_temporary_folders_are_removed_on_the_next_run(tmp_path):
    import os

    from seislvl.io_safe import remove_stale_siblings, replace_dir

    target = tmp_path / "out"
    dead = tmp_path / ".out.999999999.abc.tmp"  # no such process
    alive = tmp_path / f".out.{os.getppid()}.def.tmp"  # a running process: in use
    other = tmp_path / ".outer.1.x.tmp"  # another target's
    for d in (dead, alive, other):
        d.mkdir()
    (tmp_path / ".out.999999999.ghi.tmp.xml").write_text("half")
    with replace_dir(target) as tmp:
        (tmp / "a.txt").write_text("a")
    assert (target / "a.txt").exists() and alive.exists() and other.exists()
    assert not dead.exists() and not (tmp_path / ".out.999999999.ghi.tmp.xml").exists()
    assert remove_stale_siblings(target) == []


@pytest.mark.parametrize(
    ("argv", "field"),
    [
        (("modes", "--set", "leg_circle_radius_m=1e308"), "leg_circle_radius_m"),
        (("modes", "--set", "leg_masses_kg=1e-308"), "leg_masses_kg[0]"),
        (("sweep", "mass", "--max", "1e308", "--n", "3"), "total_mass_kg"),
        (("invert", "mc", "--fx", "45", "--fy", "45", "--sigma", "1e-308"), "--sigma"),
        (("ground", "--radius", "1e-308", "--E", "2e7"), "--radius"),
    ],
)
def test_values_outside_their_physical_range_are_refused_by_name(capsys, argv, field):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == "" and field in err and "internal error" not in err


def test_a_sensor_far_away_and_a_huge_toml_integer_are_refused(tmp_path):
    import dataclasses

    from seislvl.frequency import default_layout
    from seislvl.model import load_config

    s = default_layout().sensors[0]
    with pytest.raises(ConfigError, match=r"position_m.*within 10 m"):
        dataclasses.replace(s, position_m=(1e300, 0.0, 0.0))
    path = tmp_path / "huge.toml"
    path.write_text("kh_g = 1" + "0" * 400 + "\n")
    with pytest.raises(ConfigError, match=r"kh_g: .*within double precision"):
        load_config(path)


def test_an_ill_conditioned_layout_is_refused_by_the_calibration(capsys, tmp_path):
    from seislvl.frequency import layout_variants, save_layout
    from seislvl.rotation import calibration_monte_carlo, hp3_wavefield

    bad = layout_variants()["vertical SP by leg 1"]  # cond(T) about 1e17: singular
    with pytest.raises(ConfigError, match=r"layout: invalid value 'cond\(T\)"):
        calibration_monte_carlo(get_preset("fig13").config, hp3_wavefield(seed=0), layout=bad)
    save_layout(bad, tmp_path / "bad.toml")
    code, _, err = run(capsys, "calibration", "--layout", str(tmp_path / "bad.toml"), "--draws",
                       "2")  # fmt: skip
    assert code == 2 and "<= 1e+06" in err and "--force" in err


def test_a_helper_process_ends_with_its_parent(tmp_path):
    """The figure helper watches the process that started it: killed, the helper ends too."""
    import os
    import signal
    import subprocess
    import sys
    import time

    code = (
        "import os, sys, time\n"
        "from seislvl.report.render import end_with_parent\n"
        "pid = os.fork()\n"
        "if pid == 0:\n"
        "    end_with_parent(os.getppid(), poll_s=0.1)\n"
        "    time.sleep(30)\n"
        "    os._exit(1)\n"
        "print(pid, flush=True)\n"
        "time.sleep(30)\n"
    )
    parent = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    child = int(parent.stdout.readline())
    os.kill(parent.pid, signal.SIGKILL)
    parent.wait()
    for _ in range(50):
        try:
            os.kill(child, 0)
        except ProcessLookupError:
            break
        try:  # reap it if it became ours
            os.waitpid(child, os.WNOHANG)
        except ChildProcessError:
            pass
        time.sleep(0.1)
    else:
        os.kill(child, signal.SIGKILL)
        raise AssertionError("the helper outlived its parent")


def test_the_export_says_how_the_overall_sensitivity_moved():
    """ObsPy recomputes the overall sensitivity from the stages: for InSight's EHU RESP that
    is +0.19 % from the stated value, of which +0.175 % is the RESP's own stages."""
    from conftest import insight_path

    from seislvl.response import lvl_channel_export, read_channel_response

    cr = read_channel_response(insight_path("sp_resp"), None)
    text = lvl_channel_export(get_preset("fig13").config, cr, sensor="SP1").format_text()
    line = text.splitlines()[2]
    assert "recomputed from the stages: +0.191 % from the stated" in line
    assert "(the original stages alone: +0.175 %)" in line


def test_a_connection_lost_during_the_request_blames_the_network(monkeypatch):
    """The client is made (services discovered), then the request itself times out: the
    message names the network; a request the data centre answers with no data names the
    request."""
    import obspy.clients.fdsn
    from obspy.clients.fdsn.header import FDSNNoDataException

    from seislvl.response import fetch_inventory, fetch_waveforms

    class Client:
        def __init__(self, base_url, timeout):
            pass

        def get_stations(self, **kw):
            raise TimeoutError("timed out")

        def get_waveforms(self, *a):
            raise FDSNNoDataException("No data available for request.")

    monkeypatch.setattr(obspy.clients.fdsn, "Client", Client)
    with pytest.raises(DataError, match=r"^network: .*while requesting XB\.ELYSE\.03\.BH\?"):
        fetch_inventory()
    with pytest.raises(DataError, match=r"^FDSN request: .*No data available"):
        fetch_waveforms("2019-05-22T23:19:27", "2019-05-22T23:29:27")
