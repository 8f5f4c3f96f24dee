"""The synthetic HP3 wavefield at the feet and its MiniSEED/JSON form (Sect. 5.2, Fig. 24)."""

import dataclasses
import json
import math

import numpy as np
import pytest

from seislvl.errors import ConfigError, DataError
from seislvl.frames import rotate_horizontal
from seislvl.rotation import fig24_distance_m, hp3_wavefield, plane_love_wave, read_hp3, write_hp3


def test_fig24_geometry():
    """Fig. 24 caption: HP3 at 8 deg, feet at -172, 68, -52 deg: foot 1 is opposite the mole
    and HP3 sees feet 2 and 3 5.8 deg either side of the line through foot 1."""
    rec = hp3_wavefield()
    d = rec.feet_xy - rec.source_xy
    az = np.degrees(np.arctan2(d[:, 1], d[:, 0]))
    assert az[0] == pytest.approx(0.0, abs=1e-9)
    assert sorted(np.abs(az[1:])) == pytest.approx([5.8, 5.8], abs=1e-9)
    r = np.linalg.norm(d, axis=1)
    assert r[0] > r[1] == pytest.approx(r[2])
    assert np.linalg.norm(rec.source_xy) == pytest.approx(fig24_distance_m())
    assert 1.1 < fig24_distance_m() < 1.2  # Brinkman et al. 2022: about 1.2 m


def test_source_and_love_wave_directions_follow_the_frames_convention():
    """Azimuths are anticlockwise from +X (seislvl.frames): the source sits at
    ``d (cos a, sin a)``, and a plane Love wave along ``a`` moves the ground only along the
    turned frame's second axis (z x p)."""
    rec = hp3_wavefield(distance_m=2.0, azimuth_deg=30.0)
    assert rec.source_xy == pytest.approx(2.0 * np.array([np.cos(np.pi / 6), np.sin(np.pi / 6)]))
    assert rec.propagation_azimuth_deg == pytest.approx(-150.0)
    love = plane_love_wave(azimuth_deg=37.0)
    along, across = rotate_horizontal(love.displacement[0, :2], 37.0)
    assert np.abs(along).max() < 1e-12 * np.abs(across).max()
    with pytest.raises(ConfigError, match="azimuth_deg"):
        plane_love_wave(azimuth_deg=math.nan)


def test_arrivals_past_the_end_do_not_wrap_to_the_start():
    """1000 m away at 150 m/s the first stroke (0.5 s) arrives at 7.2 s and the second after
    the end of the 10 s record: zero-padding the propagation (seislvl.dsp) keeps that one
    from reappearing at the start, so the record is quiet before the first arrival."""
    rec = hp3_wavefield(distance_m=1000.0)
    t = rec.time_s
    vertical = rec.displacement[:, 2]
    assert np.abs(vertical[:, t < 6.9]).max() < 1e-6 * np.abs(vertical).max()


def test_hp3_record_protocol(tmp_path):
    """to_dict is JSON-ready (an unknown or dispersive velocity is None), the text names the
    geometry, plot draws the three feet."""
    import matplotlib.pyplot as plt

    rec = hp3_wavefield()
    d = rec.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["source_distance_m"] == pytest.approx(fig24_distance_m())
    assert d["phase_velocity_m_s"] == 150.0 and d["samples"] == rec.displacement.shape[-1]
    assert len(d["peak_displacement_m"]) == 3 and all(len(p) == 3 for p in d["peak_displacement_m"])
    assert "1.128 m" in str(rec) and "150 m/s" in rec.format_text()
    dispersive = hp3_wavefield(distance_m=5.0, strokes=1, phase_velocity=lambda f: 100 + f)
    assert dispersive.to_dict()["phase_velocity_m_s"] is None and "dispersive" in str(dispersive)
    write_hp3(dispersive, str(tmp_path))
    back = read_hp3(str(tmp_path))
    assert math.isnan(back.phase_velocity) and "unknown" in str(back)
    json.dumps(back.to_dict(), allow_nan=False)
    ax = rec.plot().ax
    assert len(ax.lines) == 3 and "displacement" in ax.get_ylabel()
    _, given = plt.subplots()
    assert dataclasses.replace(rec).plot(ax=given).ax is given
    plt.close("all")


def test_read_hp3_checks_the_geometry_against_the_records(tmp_path):
    """The records are the truth for the timing: a JSON rate that disagrees with the
    MiniSEED, a trace starting 10 ms late, a dead foot, unequal lengths, a missing key,
    fs_hz = 0 and collinear feet are each refused with one message naming the problem
    (they gave 291/674 m/s, -44.6 m/s, 4.5e8 m/s or tracebacks)."""
    import json

    import obspy

    from seislvl.rotation import read_hp3, write_hp3

    good = tmp_path / "good"
    write_hp3(hp3_wavefield(), str(good))
    assert read_hp3(str(good)).displacement.shape[:2] == (3, 3)

    def variant(name, edit_meta=None, edit_stream=None):
        d = tmp_path / name
        write_hp3(hp3_wavefield(), str(d))
        if edit_meta:
            meta = json.loads((d / "hp3.json").read_text())
            edit_meta(meta)
            (d / "hp3.json").write_text(json.dumps(meta))
        if edit_stream:
            st = obspy.read(str(d / "hp3_feet.mseed"))
            edit_stream(st)
            st.write(str(d / "hp3_feet.mseed"), format="MSEED", encoding="FLOAT64")
        return str(d)

    def late(st):
        st[4].stats.starttime += 0.01

    def dead(st):
        for tr in st.select(station="F2"):
            tr.data = np.zeros_like(tr.data)

    def short(st):
        st[0].data = st[0].data[:-10]

    cases = {
        "rate": (lambda m: m.update(fs_hz=1000.0), None, "sampling rate"),
        "late": (None, late, "start times"),
        "dead": (None, dead, "F2"),
        "short": (None, short, "lengths"),
        "key": (lambda m: m.pop("feet_xy_m"), None, "feet_xy_m"),
        "zero": (lambda m: m.update(fs_hz=0), None, "fs_hz"),
        "line": (lambda m: m.update(feet_xy_m=[[0, 0], [1, 0], [2, 0]]), None, "one line"),
    }
    for name, (meta, stream, words) in cases.items():
        with pytest.raises(DataError, match=words):
            read_hp3(variant(name, meta, stream))
