"""A described instrument on a physical ground (seislvl.frequency.instrument_ground): on
the described LVL the same resonances, Q and damping budget as damped_modes (the assembler
against Eqs. 1-13); its static springs those of spring_config; a lander's Q independent of
Vs and its frequencies proportional to it (rigid legs: a0 fixed); an exactly degenerate
pair followed as a plane; feet it cannot map refused by name; `seislvl modes --instrument
NAME --ground PRESET` with the shipped instrument's own feet."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from seislvl.cli import main
from seislvl.errors import ConfigError
from seislvl.frequency.damped_modes import MAC_MIN, damped_modes
from seislvl.frequency.instrument_ground import (
    ground_under,
    instrument_damped_modes,
    instrument_feet,
    instrument_on_ground,
    instrument_response_on_ground,
)
from seislvl.frequency.instrument_registry import get_shipped
from seislvl.frequency.instrument_sensors import instrument_output
from seislvl.frequency.physical import spring_config
from seislvl.frequency.sensors import sensor_response
from seislvl.frequency.transfer import frequency_response
from seislvl.ground.foundation import static_foot_stiffness
from seislvl.ground.ground_presets import get_ground_preset
from seislvl.ground.site import PhysicalGround
from seislvl.model import get_preset, stiffness_matrix
from seislvl.model.assembly import assemble
from seislvl.model.lvl_instrument import lvl_instrument

GROUNDS = {
    "half-space": PhysicalGround(),
    "layer": get_ground_preset("mojave").ground,
    "per-foot, lossy legs": PhysicalGround(vs_m_s=(50.0, 63.0, 80.0), xi=0.02, structure_q=40.0),
}


@pytest.mark.parametrize("preset", ["fig13", "fig14"])
@pytest.mark.parametrize("ground", list(GROUNDS), ids=str)
def test_the_described_lvl_gives_damped_modes(preset, ground):
    """Frequencies 1e-9, Q 1e-7, budget shares 1e-7 against damped_modes; azimuths within
    1e-3 deg (0.01 deg where the pair is split by less than 1e-6)."""
    cfg = get_preset(preset).config
    g = GROUNDS[ground]
    ref = damped_modes(cfg, g, check=False)
    got = instrument_damped_modes(lvl_instrument(cfg), g)
    np.testing.assert_allclose(got.frequencies_hz, ref.frequencies_hz, rtol=1e-9)
    np.testing.assert_allclose(got.q, ref.q, rtol=1e-7)
    for a, b in zip(got.modes, ref.modes, strict=True):
        for k in b.budget:
            assert a.budget[k] == pytest.approx(b.budget[k], abs=1e-7)
        split = abs(ref.frequencies_hz[1] / ref.frequencies_hz[0] - 1)
        d = abs(a.azimuth_deg - b.azimuth_deg) % 180
        assert min(d, 180 - d) < (1e-3 if split > 1e-6 else 1e-2)


def test_static_springs_are_spring_configs():
    """At 0 Hz the physical ground is the spring model: the described LVL's K on the
    ground's static springs is stiffness_matrix(spring_config) (1e-12)."""
    cfg = get_preset("fig13").config
    g = GROUNDS["per-foot, lossy legs"]
    k = assemble(instrument_on_ground(lvl_instrument(cfg), g)).k
    ref = stiffness_matrix(spring_config(cfg, g))
    assert np.max(np.abs(k - ref)) <= 1e-12 * np.max(np.abs(ref))


def test_a_landers_q_does_not_depend_on_vs():
    """On rigid legs every stiffness is the ground's and the frequency goes as Vs, so the
    dimensionless frequency a0 = omega a / Vs, and with it Q, is the same on every Vs: twice
    the Vs, twice the frequencies (1e-8), the same Q (1e-6); the static springs are
    static_foot_stiffness of the footpad."""
    lander = get_shipped("lander", get_preset("fig13").config)
    slow = ground_under(lander, PhysicalGround(vs_m_s=(40.0,) * 3, xi=(0.0,) * 3))
    fast = ground_under(lander, PhysicalGround(vs_m_s=(80.0,) * 3, xi=(0.0,) * 3))
    a = instrument_damped_modes(lander, slow, which="all")
    b = instrument_damped_modes(lander, fast, which="all")
    np.testing.assert_allclose(b.frequencies_hz / a.frequencies_hz, 2.0, rtol=1e-8)
    np.testing.assert_allclose(b.q, a.q, rtol=1e-6)
    k = static_foot_stiffness(slow.material(0), slow.foot(0))
    on = instrument_on_ground(lander, slow)
    assert on.links[0].k_h == pytest.approx(k["horizontal"], rel=1e-12)
    assert on.links[1].k_rx == pytest.approx(k["rocking"], rel=1e-12)


def test_an_exactly_degenerate_pair_is_followed_as_a_plane():
    """The plate's threefold symmetry makes its pair exactly degenerate: both found, at one
    frequency, each iteration's MAC at least MAC_MIN, nothing uncertified, JSON without
    NaN."""
    plate = get_shipped("geophone-plate", get_preset("fig13").config)
    g = get_ground_preset("insight-prelanding").ground
    r = instrument_damped_modes(plate, g)
    assert len(r.modes) == 2 and r.frequencies_hz[1] == pytest.approx(r.frequencies_hz[0],
                                                                       rel=1e-9)  # fmt: skip
    assert all(m.mac >= MAC_MIN for m in r.modes)
    assert not any("not certified" in f for f in r.flags)
    assert any("half-power" in f for f in r.flags)
    assert json.dumps(r.to_dict(), allow_nan=False)


def test_feet_it_cannot_map_are_refused_by_name():
    """Two tilt links on one foot; torsion at the ground; a ground whose three feet differ
    under an instrument of four feet; no point link to the ground."""
    cfg = get_preset("fig13").config
    lvl = lvl_instrument(cfg)
    assert instrument_feet(lvl)[0] == ("foot1", "ground_tilt1")
    plate = get_shipped("geophone-plate", cfg)
    links = list(plate.links)
    extra = dataclasses.replace(links[1], name="spike1 again")
    twice = dataclasses.replace(plate, links=(*links, extra))
    with pytest.raises(ConfigError, match="spike1 again"):
        instrument_feet(twice)
    links[1] = dataclasses.replace(links[1], k_rz=5.0)
    with pytest.raises(ConfigError, match="k_rz"):
        instrument_feet(dataclasses.replace(plate, links=tuple(links)))
    four = dataclasses.replace(plate, links=(*plate.links, dataclasses.replace(
        plate.links[0], name="spike4", point_m=(0.0, 0.0, 0.0))))  # fmt: skip
    with pytest.raises(ConfigError, match="ground"):
        instrument_damped_modes(four, GROUNDS["per-foot, lossy legs"])
    assert len(instrument_damped_modes(four, PhysicalGround()).modes) == 2


def test_modes_of_an_instrument_on_a_ground_preset(capsys):
    """`modes --instrument lander --ground insight`: exit 0, the lander's own 0.3 m
    footpads (not the preset's SEIS foot), JSON without NaN; `--translation-only` refused."""
    assert main(["modes", "--instrument", "lander", "--ground", "insight", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["ground"]["radius_m"] == [0.15, 0.15, 0.15] and len(doc["modes"]) == 2
    assert main(["modes", "--instrument", "lander", "--translation-only"]) == 2
    assert "--translation-only" in capsys.readouterr().err


@pytest.mark.parametrize("preset", ["fig13", "fig14"])
@pytest.mark.parametrize("ground", list(GROUNDS), ids=str)
def test_the_described_lvls_response_on_a_ground_is_eq14s(preset, ground):
    """The platform's response (to rigid ground motion and to each foot's) and the six
    sensors' on a physical ground, solved on the assembler's matrices, against
    frequency_response / sensor_response on Eqs. 1-14 and 22 with the same impedances
    (direct solves): 1e-11 relative."""
    cfg = get_preset(preset).config
    g = GROUNDS[ground]
    f = np.linspace(0.5, 80.0, 90)
    got = instrument_response_on_ground(lvl_instrument(cfg), g, f)
    ref = frequency_response(cfg, f, ground=g, method="direct")
    assert got.output_names == ref.output_names
    assert np.max(np.abs(got.values - ref.values)) <= 1e-11 * np.max(np.abs(ref.values))
    got = instrument_output(lvl_instrument(cfg), f, output="sensors", ground=g)
    ref = sensor_response(cfg, f, ground=g, method="direct")
    assert np.max(np.abs(got.values - ref.values)) <= 1e-11 * np.max(np.abs(ref.values))
    got = instrument_response_on_ground(lvl_instrument(cfg), g, f, inputs="feet")
    ref = frequency_response(cfg, f, ground=g, method="direct", inputs="feet")
    assert got.input_names == ref.input_names
    assert np.max(np.abs(got.values - ref.values)) <= 1e-11 * np.max(np.abs(ref.values))


def test_a_lander_on_a_ground_follows_it_slowly_and_peaks_at_its_damped_mode(capsys):
    """At 0.01 Hz the deck moves with the ground (1e-4); the gain x/x peaks within the
    damped pair's half-power band, f (1 +- 1/(2Q)); `tf --instrument lander --ground
    insight` names the footpads' radius and the instrument, and takes --input foot1."""
    lander = get_shipped("lander", get_preset("fig13").config)
    g = ground_under(lander, get_ground_preset("insight").ground)
    slow = instrument_response_on_ground(lander, g, [0.01])
    assert abs(slow.get("platform x", "ground x")[0] - 1) < 1e-4
    pair = instrument_damped_modes(lander, g).modes[0]
    f = np.linspace(0.5 * pair.freq_hz, 1.5 * pair.freq_hz, 2001)
    gain = np.abs(instrument_response_on_ground(lander, g, f).get("platform x", "ground x"))
    peak = f[np.argmax(gain)]
    assert abs(peak / pair.freq_hz - 1) < 1 / (2 * pair.q)
    assert main(["tf", "--instrument", "lander", "--ground", "insight", "--n", "30"]) == 0
    out = capsys.readouterr().out
    assert "instrument lander" in out and "disk a 0.15 m" in out
    assert main(["tf", "--instrument", "lander", "--ground", "insight", "--input", "foot1",
                 "--n", "20"]) == 0  # fmt: skip
    assert "foot1 x" in capsys.readouterr().out


def test_a_written_instrument_keeps_its_feet(tmp_path, capsys):
    """`instruments --write lander FILE` then `modes --instrument FILE --ground insight`
    gives the shipped name's numbers (its 0.15 m footpads travel in the file's [foot]); the
    TOML round trip is exact; a bad foot is refused by name, one without stands on the
    ground's own foot."""
    from seislvl.model.instrument import Foot, load_instrument

    path = tmp_path / "lander.toml"
    assert main(["instruments", "--write", "lander", str(path)]) == 0
    capsys.readouterr()
    shipped = get_shipped("lander", get_preset("fig13").config)
    assert load_instrument(path) == shipped and shipped.foot == Foot(0.15)
    outs = []
    for name in ("lander", str(path)):
        assert main(["modes", "--instrument", name, "--ground", "insight", "--json"]) == 0
        outs.append(json.loads(capsys.readouterr().out))
    assert outs[0]["modes"] == outs[1]["modes"] and outs[1]["ground"]["radius_m"] == [0.15] * 3
    bad = path.read_text().replace("radius_m = 0.15", "radius_m = -1")
    (tmp_path / "bad.toml").write_text(bad)
    assert main(["modes", "--instrument", str(tmp_path / "bad.toml")]) == 2
    assert "foot.radius_m" in capsys.readouterr().err
    bare = dataclasses.replace(shipped, foot=None)
    g = get_ground_preset("insight").ground
    assert ground_under(bare, g) is g and ground_under(shipped, g).radius_m == (0.15,) * 3
