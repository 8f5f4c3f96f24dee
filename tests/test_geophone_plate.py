"""The three-spike geophone base plate (seislvl.model.geophone_plate,
seislvl.frequency.geophone_plate): the case the paper builds on (Sect. 4.1, introduction:
Bagaini and Barajas-Olalde 2007, spikes 50-65 mm apart, resonances of about 100 Hz).

Checked: the spikes' geometry; the vertical and yaw modes against their closed forms; the
sway mode against the sliding limit sqrt(3 kh / m) it approaches when rocking is made stiff;
the scaling laws (every frequency as Vs and as 1 / sqrt(mass), so the Vs for 100 Hz as
sqrt(mass)); the two spike models bracketing each other; the root search's round trip; the
refusals; the shipped instrument through the command line."""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest

from seislvl.cli import main
from seislvl.errors import ConfigError
from seislvl.frequency.geophone_plate import (
    SPIKE_MODELS,
    plate_on_ground,
    plate_resonances,
    vs_for_horizontal_hz,
)
from seislvl.ground.foundation import FootGeometry, static_foot_stiffness
from seislvl.ground.impedance import HalfSpace
from seislvl.model.assembly import assemble
from seislvl.model.geophone_plate import (
    CG_HEIGHT_M,
    MASS_KG,
    PUBLISHED_HZ,
    SPACING_M,
    SPACING_RANGE_M,
    SPIKE_DIAMETER_M,
    SPIKE_LENGTH_M,
    geophone_plate_instrument,
)
from seislvl.model.instrument_modes import instrument_modes


def _pair_hz(modes) -> float:
    return float(modes.frequencies_hz[modes.horizontal_resonances().indices[0]])


def test_spikes_stand_on_the_published_spacing():
    """The triangle's side is the middle of the paper's 50-65 mm, every spike that far from
    the other two, and the centre of gravity above their centroid."""
    assert SPACING_RANGE_M[0] < SPACING_M < SPACING_RANGE_M[1]
    inst = geophone_plate_instrument(1e5, 2e5, 5.0)
    tips = [np.array(k.point_m) for k in inst.links if hasattr(k, "point_m")]
    assert len(tips) == 3
    for a, b in itertools.combinations(tips, 2):
        assert np.linalg.norm(a - b) == pytest.approx(SPACING_M, rel=1e-12)
    np.testing.assert_allclose(np.mean(tips, axis=0)[:2], 0.0, atol=1e-15)
    assert inst.bodies[0].cg_m[2] == CG_HEIGHT_M and assemble(inst).m.shape == (6, 6)


@pytest.mark.parametrize("model", SPIKE_MODELS)
def test_vertical_and_yaw_have_their_closed_forms(model):
    """With springs computed here from the foot library directly: vertical
    sqrt(3 kv / m) and yaw sqrt(3 kh r^2 / Jz) (r the spikes' circumradius, Jz = m r^2 / 2;
    no torsion spring at the spikes), each over 2 pi, to 1e-9."""
    vs, rho, nu = 137.0, 1400.0, 0.3
    depth = SPIKE_LENGTH_M if model == "sunk" else 0.0
    k = static_foot_stiffness(HalfSpace(rho, vs, nu),
                              FootGeometry(SPIKE_DIAMETER_M / 2, embedment_m=depth))  # fmt: skip
    m = plate_on_ground(vs, spike_model=model, density_kg_m3=rho, poisson=nu)
    f = dict(zip((m.dominant(j)[0] for j in range(6)), m.frequencies_hz, strict=True))
    r = SPACING_M / math.sqrt(3)
    assert f["platform uz"] == pytest.approx(
        math.sqrt(3 * k["vertical"] / MASS_KG) / (2 * math.pi), rel=1e-9)  # fmt: skip
    assert f["platform rz"] == pytest.approx(
        math.sqrt(3 * k["horizontal"] * r**2 / (MASS_KG * r**2 / 2)) / (2 * math.pi), rel=1e-9
    )


def test_sway_tends_to_sliding_when_rocking_is_stiff():
    """The sway pair lies below the pure sliding frequency sqrt(3 kh / m) / (2 pi) (the
    rocking it couples to lowers it) and tends to it as the vertical and rocking springs
    grow (1e-5 with them 1e6 times stiffer)."""
    kh = 1e5
    sliding = math.sqrt(3 * kh / MASS_KG) / (2 * math.pi)
    soft = _pair_hz(instrument_modes(geophone_plate_instrument(kh, 2e5, 5.0)))
    stiff = _pair_hz(instrument_modes(geophone_plate_instrument(kh, 2e11, 5e6)))
    assert soft < sliding and stiff == pytest.approx(sliding, rel=1e-5)


def test_frequencies_scale_as_vs_and_as_one_over_root_mass():
    """Every spring is proportional to G = rho Vs^2 and every mass and inertia to the mass:
    doubling Vs doubles every frequency, four times the mass halves them (1e-9), so the Vs
    for a given frequency goes as sqrt(mass) (1e-8); the sunk spike is stiffer than the
    surface one at every Vs."""
    r = plate_resonances([50.0, 100.0])
    for model in SPIKE_MODELS:
        assert r.horizontal_hz[model][1] / r.horizontal_hz[model][0] == pytest.approx(2, rel=1e-9)
        light = plate_on_ground(100.0, spike_model=model).frequencies_hz
        heavy = plate_on_ground(100.0, spike_model=model, mass_kg=4 * MASS_KG).frequencies_hz
        np.testing.assert_allclose(light / heavy, 2.0, rtol=1e-9)
        v1 = vs_for_horizontal_hz(spike_model=model)
        v4 = vs_for_horizontal_hz(spike_model=model, mass_kg=4 * MASS_KG)
        assert v4 / v1 == pytest.approx(2.0, rel=1e-8)
    assert np.all(r.horizontal_hz["sunk"] > r.horizontal_hz["surface"])
    assert r.vs_for_published["sunk"] < r.vs_for_published["surface"]


@pytest.mark.parametrize("model", SPIKE_MODELS)
def test_the_vs_found_gives_the_published_resonance(model):
    """Round trip: the Vs the root search returns puts the pair at 100 Hz (1e-9)."""
    vs = vs_for_horizontal_hz(PUBLISHED_HZ, spike_model=model)
    assert _pair_hz(plate_on_ground(vs, spike_model=model)) == pytest.approx(PUBLISHED_HZ, rel=1e-9)


def test_the_sunk_spike_is_flagged_past_its_formulas():
    """A spike sunk its length is past the embedment factors' D/a <= 2: flagged in the
    result and its text; the surface spike carries no flag."""
    r = plate_resonances([137.0])
    assert any("beyond" in f for f in r.flags["sunk"]) and not r.flags["surface"]
    text = str(r)
    assert "needs Vs" in text and "beyond" in text
    doc = r.to_dict()
    assert json.dumps(doc, allow_nan=False) and doc["published_hz"] == PUBLISHED_HZ
    assert r.plot().ax.get_ylabel() == "horizontal resonance [Hz]"


@pytest.mark.parametrize(
    "call, field",
    [
        (lambda: plate_on_ground(0.5), "vs_m_s"),
        (lambda: plate_on_ground(True), "vs_m_s"),
        (lambda: plate_on_ground(100.0, spike_model="pile"), "spike_model"),
        (lambda: plate_on_ground(100.0, mass_kg=0.0), "mass_kg"),
        (lambda: geophone_plate_instrument(1e5, 1e5, 1.0, spacing_m=-0.05), "spacing_m"),
        (lambda: vs_for_horizontal_hz(math.nan), "target_hz"),
        (lambda: vs_for_horizontal_hz(1e7), "target_hz"),
        (lambda: plate_resonances([100.0, 6000.0]), "vs_m_s"),
    ],
)
def test_bad_input_is_refused_by_name(call, field):
    """Each bad input raises ConfigError naming its field."""
    with pytest.raises(ConfigError, match=field):
        call()


def test_the_shipped_plate_on_the_command_line(capsys):
    """`seislvl modes --instrument geophone-plate` names its pair (degenerate by symmetry);
    `--set` of a spring is refused in one line (its description holds its springs)."""
    assert main(["modes", "--instrument", "geophone-plate", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert json.dumps(doc, allow_nan=False)
    assert main(["modes", "--instrument", "geophone-plate", "--set", "kh_g=1e5"]) == 2
    err = capsys.readouterr().err
    assert "--set" in err and len(err.strip().splitlines()) == 1
