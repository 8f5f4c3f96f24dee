"""Per-foot grounds in the joint inversion (a tilted deployment: Table 1 rows 2-5, the feet on
different ground): each foot's Vs drawn on its own, the batched pair against damped_modes,
and what the data can and cannot tell apart."""

import dataclasses

import numpy as np
import pytest
import tomli_w

import seislvl.frequency.joint_forward as jf
from seislvl import preset_config
from seislvl.errors import ConfigError
from seislvl.frequency.damped_modes import damped_modes
from seislvl.frequency.joint import JointData, joint_inversion
from seislvl.ground.ground_priors import (
    PRIOR_PRESETS,
    GroundPriors,
    ParameterPrior,
    load_priors,
)
from seislvl.ground.site import PhysicalGround, with_ground_fields

LVL = preset_config("mars-nominal")
FIXED = {"poisson": 0.3, "density_kg_m3": 1400.0, "xi": 0.02}
TRUTH_VS = (55.0, 70.0, 85.0)


def test_per_foot_draws_are_solved_as_damped_modes_solves_them():
    """Twelve InSight draws with each foot's Vs its own: the batched pair within 1e-6 in
    frequency and 1e-5 in Q of damped_modes; the pair splits (the feet differ)."""
    priors = dataclasses.replace(PRIOR_PRESETS["insight"], per_foot=("vs_m_s",))
    draws = priors.draw(np.random.default_rng(3), 12)
    assert draws["vs_m_s"].shape == (12, 3) and draws["poisson"].shape == (12, 3)
    forward = jf.pair_forward(LVL, priors.base)
    pred = jf.predict_pair(
        forward,
        **{k: draws[k] for k in ("vs_m_s", "poisson", "density_kg_m3", "xi", "structure_q")},
    )
    assert pred.converged.all() and (np.diff(pred.freq_hz, axis=1) > 1e-4).all()
    check = jf.check_against_damped_modes(forward, draws, np.arange(12))
    assert check["max_rel_freq"] < 1e-6 and check["max_rel_q"] < 1e-5


@pytest.fixture(scope="module")
def tilted():
    truth = with_ground_fields(PhysicalGround(), vs_m_s=TRUTH_VS, **FIXED)
    modes = damped_modes(LVL, truth, check=False).modes
    data = JointData(tuple(m.freq_hz for m in modes), (0.2, 0.2), tuple(m.q for m in modes),
                     tuple(0.1 * m.q for m in modes), tuple(m.azimuth_deg for m in modes),
                     (3.0, 3.0))  # fmt: skip
    priors = GroundPriors({"vs_m_s": ParameterPrior("uniform", 45.0, 95.0),
                           **{k: ParameterPrior("fixed", v, v) for k, v in FIXED.items()}},
                          per_foot=("vs_m_s",))  # fmt: skip
    return data, priors, joint_inversion(LVL, data, priors, draws=150_000, seed=1)


def test_the_foot_the_directions_single_out_is_recovered(tilted):
    """Vs 55 / 70 / 85 m/s under feet 1-3; two frequencies, their Q and their directions:
    foot 2's Vs is constrained (inside its 95 % interval, to a few per cent), feet 1 and 3
    are not told apart (the mirror through foot 2 gives the same pair and directions modulo
    180), so each one's interval spans both their values; directions are used."""
    _, _, r = tilted
    assert r.ess >= 50 and not any("directions not used" in f for f in r.flags)
    s = r.summary
    assert s["vs_m_s.2"][0] < TRUTH_VS[1] < s["vs_m_s.2"][4]
    assert (s["vs_m_s.2"][4] - s["vs_m_s.2"][0]) < 0.1 * TRUTH_VS[1]
    for foot in ("vs_m_s.1", "vs_m_s.3"):
        assert s[foot][0] < TRUTH_VS[0] and s[foot][4] > TRUTH_VS[2]
    assert any(t.startswith("vs_m_s.2 is constrained") for t in r.statements)
    assert any(t.startswith("vs_m_s.1 is not constrained") for t in r.statements)
    assert len(r.corner().axes) == 6  # three columns: a triangle of six panels


def test_per_foot_priors_in_toml_and_refused_by_name(tmp_path):
    """per_foot = ["vs_m_s"] in a prior file round-trips; the legs' Q, a fixed prior or a name
    the priors do not hold are refused naming per_foot."""
    data = {"vs_m_s": {"kind": "uniform", "low": 40.0, "high": 90.0},
            "poisson": {"kind": "fixed", "low": 0.3, "high": 0.3},
            "density_kg_m3": {"kind": "uniform", "low": 1300.0, "high": 1500.0},
            "per_foot": ["vs_m_s"]}  # fmt: skip
    path = tmp_path / "tilted.toml"
    path.write_text(tomli_w.dumps(data), encoding="utf-8")
    assert load_priors(path).per_foot == ("vs_m_s",)
    base = {k: v for k, v in data.items() if k != "per_foot"}
    for bad in (["structure_q"], ["poisson"], ["vp_m_s"], "vs_m_s"):
        path.write_text(tomli_w.dumps({**base, "per_foot": bad}), encoding="utf-8")
        with pytest.raises(ConfigError, match="per_foot"):
            load_priors(path)
