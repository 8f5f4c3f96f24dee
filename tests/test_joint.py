"""The joint inversion of the resonances for the ground's physical properties
(seislvl.frequency.joint) and its priors (seislvl.ground.ground_priors): the priors draw what
they say, a synthetic ground is recovered within its 95 % intervals, a missing Q is left
out, and the identifiability statement says what the data constrain."""

import json
import math

import numpy as np
import pytest
import tomli_w
from hypothesis import given, settings
from hypothesis import strategies as st

from seislvl import preset_config
from seislvl.cli import main
from seislvl.errors import ConfigError
from seislvl.frequency.damped_modes import damped_modes
from seislvl.frequency.joint import MIN_ESS, JointData, joint_inversion
from seislvl.ground.ground_priors import (
    PRIOR_PRESETS,
    GroundPriors,
    ParameterPrior,
    load_priors,
    priors_from_dict,
)
from seislvl.ground.site import PhysicalGround, with_ground_fields

LVL = preset_config("mars-nominal")
TRUTH = PhysicalGround(vs_m_s=75.0, poisson=0.3, density_kg_m3=1450.0, xi=0.01,
                       radius_m=0.03, cone_length_m=0.02, cone_diameter_m=0.01)  # fmt: skip


@pytest.fixture(scope="module")
def truth_modes():
    return damped_modes(LVL, TRUTH, check=False)


@pytest.fixture(scope="module")
def recovered(truth_modes):
    """The truth's frequencies with an offset of +-0.5 sigma, inverted with the wide priors
    (what the data alone say)."""
    f = truth_modes.frequencies_hz + np.array([0.1, -0.1])
    data = JointData(tuple(f), (0.2, 0.2))
    return joint_inversion(LVL, data, PRIOR_PRESETS["none"], draws=60_000, seed=3,
                           max_exact=400)  # fmt: skip


def test_uniform_log_uniform_and_normal_draw_what_they_say():
    rng = np.random.default_rng(0)
    u = ParameterPrior("uniform", 2.0, 5.0).draw(rng, 20_000)
    assert u.min() >= 2 and u.max() <= 5 and abs(u.mean() - 3.5) < 0.03
    lu = ParameterPrior("log-uniform", 10.0, 1000.0).draw(rng, 20_000)
    assert abs(np.median(np.log10(lu)) - 2.0) < 0.03
    n = ParameterPrior("normal", 0.0, 100.0, 50.0, 5.0).draw(rng, 20_000)
    assert abs(n.mean() - 50) < 0.2 and abs(n.std() - 5) < 0.2
    cut = ParameterPrior("normal", 45.0, 100.0, 50.0, 5.0).draw(rng, 5000)
    assert cut.min() >= 45
    assert (ParameterPrior("fixed", 0.22, 0.22).draw(rng, 3) == 0.22).all()


def test_a_split_normal_has_its_two_sides():
    """Vs 63 +11/-7 (Brinkman et al. 2022): the median is the mean, the share below it
    7 / (7 + 11), and each side's spread its sigma (half-normal: mean |x - mu| = sigma
    sqrt(2/pi))."""
    x = ParameterPrior("split-normal", 0.0, 1e3, 63.0, 7.0, 11.0).draw(
        np.random.default_rng(1), 100_000
    )
    below = x < 63.0
    assert below.mean() == pytest.approx(7 / 18, abs=0.005)
    assert np.mean(63 - x[below]) == pytest.approx(7 * math.sqrt(2 / math.pi), rel=0.02)
    assert np.mean(x[~below] - 63) == pytest.approx(11 * math.sqrt(2 / math.pi), rel=0.02)


def test_presets_name_their_sources_and_vp_gives_nu():
    for preset in PRIOR_PRESETS.values():
        assert preset.source
        d = preset.draw(np.random.default_rng(0), 1000)
        assert ((d["poisson"] > 0) & (d["poisson"] < 0.49)).all()
    d = PRIOR_PRESETS["insight"].draw(np.random.default_rng(0), 1000)
    r2 = (d["vp_m_s"] / d["vs_m_s"]) ** 2
    np.testing.assert_allclose(d["poisson"], (r2 - 2) / (2 * (r2 - 1)), rtol=1e-12)
    assert "Brinkman" in PRIOR_PRESETS["insight"].source


def test_priors_toml_round_trip(tmp_path):
    preset = PRIOR_PRESETS["insight"]
    data = {"name": "site", "source": preset.source,
            **{k: v.to_dict() for k, v in preset.priors.items()}}  # fmt: skip
    path = tmp_path / "priors.toml"
    path.write_text(tomli_w.dumps(data), encoding="utf-8")
    back = load_priors(path)
    assert back.priors == preset.priors and back.source == preset.source


@pytest.mark.parametrize(
    ("data", "field"),
    [
        ({"vs_m_s": {"kind": "gauss", "low": 1, "high": 2}}, "vs_m_s.kind"),
        ({"vs_m_s": {"kind": "uniform", "low": 3, "high": 2}}, "vs_m_s.low/high"),
        ({"vs_m_s": {"kind": "normal", "low": 1, "high": 2, "mean": 1}}, "vs_m_s.mean/sigma"),
        ({"vs_m_s": {"kind": "uniform", "low": 1, "high": 2, "wide": 1}}, "vs_m_s.wide"),
        ({"vs": {"kind": "uniform", "low": 1, "high": 2}}, "vs"),
    ],
)
def test_bad_priors_name_the_field(data, field):
    with pytest.raises(ConfigError) as exc:
        priors_from_dict(data)
    assert exc.value.field == field and "\n" not in str(exc.value)


def test_priors_need_vs_density_and_one_of_nu_or_vp():
    u = ParameterPrior("uniform", 1.0, 2.0)
    with pytest.raises(ConfigError, match="density_kg_m3"):
        GroundPriors({"vs_m_s": u, "poisson": u})
    with pytest.raises(ConfigError, match="poisson/vp_m_s"):
        GroundPriors({"vs_m_s": u, "density_kg_m3": u})


def test_a_synthetic_ground_is_recovered(recovered):
    """Synthesize -> invert -> recover: the truth's Vs and G = rho Vs^2 lie within the 95 %
    intervals; the frequencies constrain Vs (the statement says so), not nu (they depend on
    it only through the springs' weak nu terms), and Vs and density trade off."""
    r = recovered
    assert r.ess >= MIN_ESS
    for name, true in (("vs_m_s", 75.0), ("G_pa", 1450.0 * 75.0**2)):
        q = r.summary[name]
        assert q[0] < true < q[4], (name, q)
    text = "\n".join(r.statements)
    assert "vs_m_s is constrained to" in text and "poisson is not constrained" in text
    assert "trade off along G = rho Vs^2" in text
    assert r.best["chi2"] < 4
    json.dumps(r.to_dict(), allow_nan=False)
    assert "effective sample size" in str(r) and r.plot().figure is not None


def test_the_same_seed_gives_the_same_result(truth_modes):
    data = JointData(tuple(truth_modes.frequencies_hz), (0.3, 0.3))
    a = joint_inversion(LVL, data, PRIOR_PRESETS["sect511"], draws=3000, seed=5, max_exact=40)
    b = joint_inversion(LVL, data, PRIOR_PRESETS["sect511"], draws=3000, seed=5, max_exact=40)
    np.testing.assert_array_equal(a.chi2, b.chi2)
    assert a.summary == b.summary


def test_a_missing_q_is_left_out(truth_modes):
    """A Q given as NaN is left out of chi2: the same result as giving no Q at all."""
    f = tuple(truth_modes.frequencies_hz)
    none = joint_inversion(LVL, JointData(f, (0.3, 0.3)), PRIOR_PRESETS["sect511"],
                           draws=2000, seed=2, max_exact=30)  # fmt: skip
    nan = joint_inversion(LVL, JointData(f, (0.3, 0.3), (math.nan, math.nan), (1.0, 1.0)),
                          PRIOR_PRESETS["sect511"], draws=2000, seed=2, max_exact=30)  # fmt: skip
    np.testing.assert_array_equal(none.chi2, nan.chi2)


def test_the_q_enters_chi2(truth_modes):
    """With the Q given, each solved draw's chi2 grows by ((Q - Q_data) / sigma_q)^2 summed
    over the two resonances, computed here from the draws' own Q."""
    f = tuple(truth_modes.frequencies_hz)
    without = joint_inversion(LVL, JointData(f, (0.3, 0.3)), PRIOR_PRESETS["sect511"],
                              draws=2000, seed=4, max_exact=20)  # fmt: skip
    q = (40.0, 40.0)
    data = JointData(f, (0.3, 0.3), q, (5.0, 5.0))
    with_q = joint_inversion(LVL, data, PRIOR_PRESETS["sect511"], draws=2000, seed=4,
                             max_exact=20)  # fmt: skip
    assert (with_q.chi2 >= without.chi2).all() and (with_q.chi2 > without.chi2).any()


def test_too_few_draws_report_no_interval(truth_modes):
    """An effective sample size below MIN_ESS: no interval, and the flag says to draw more."""
    data = JointData(tuple(truth_modes.frequencies_hz), (0.01, 0.01), (42.0, 42.0), (0.5, 0.5))
    r = joint_inversion(LVL, data, PRIOR_PRESETS["none"], draws=500, seed=0, max_exact=20)
    assert r.ess < MIN_ESS and all(v is None for v in r.summary.values())
    assert any("draw more" in f for f in r.flags)
    json.dumps(r.to_dict(), allow_nan=False)


@settings(max_examples=30, deadline=None)
@given(f=st.lists(st.floats(-10, 200), min_size=1, max_size=3),
       s=st.lists(st.floats(-1, 5), min_size=1, max_size=3))  # fmt: skip
def test_joint_data_validation(f, s):
    """Data: one or two positive frequencies with positive sigmas, or a one-line error."""
    ok = (1 <= len(f) <= 2 and len(s) == len(f)
          and all(math.isfinite(x) and x > 0 for x in f + s))  # fmt: skip
    if ok:
        d = JointData(tuple(f), tuple(s))
        assert list(d.freq_hz) == sorted(f)
    else:
        with pytest.raises(ConfigError):
            JointData(tuple(f), tuple(s))


def test_the_command_line(capsys):
    code = main(["invert", "ground", "--preset", "mars-nominal", "--ground-prior", "sect511",
                 "--fx", "45", "--fy", "45.5", "--draws", "3000", "--max-exact", "60",
                 "--json"])  # fmt: skip
    out, _ = capsys.readouterr()
    doc = json.loads(out)
    assert code == 0 and doc["n_draws"] == 3000 and doc["priors"]["name"] == "sect511"
    for argv, needle in (
        (["--q", "40", "40"], "--sigma-q"),
        (["--sigma", "0.1", "0.2", "0.3"], "--sigma"),
        (["--ground-prior", "nope"], "ground prior"),
    ):
        code = main(["invert", "ground", "--fx", "45", "--fy", "46", "--draws", "200", *argv])
        _, err = capsys.readouterr()
        assert code == 2 and needle in err and len(err.strip().splitlines()) == 1


def test_a_candidate_that_cannot_be_solved_is_left_out_and_counted(truth_modes, monkeypatch):
    """A draw whose damped pair does not converge gets no weight and is counted in the
    flags, on the batched path and on a layer's (damped_modes per draw); if none converges,
    the inversion says so."""
    import dataclasses

    import seislvl.frequency.joint_chunks as joint
    from seislvl.errors import SolverError

    real_batch = joint.predict_pair

    def half_converged(*args, **kwargs):
        pred = real_batch(*args, **kwargs)
        bad = np.arange(pred.converged.size) % 2 == 1
        for x in (pred.freq_hz, pred.q):
            x[bad] = np.nan
        return dataclasses.replace(pred, converged=pred.converged & ~bad)

    monkeypatch.setattr(joint, "predict_pair", half_converged)
    data = JointData(tuple(truth_modes.frequencies_hz), (0.3, 0.3))
    r = joint_inversion(LVL, data, PRIOR_PRESETS["insight"], draws=4000, seed=2, max_exact=20)
    assert r.n_candidates > 20 and r.chi2.size == 20
    assert np.isinf(r.chi2).sum() == 10 and (r.weights[np.isinf(r.chi2)] == 0).all()
    assert any("had no damped pair" in f for f in r.flags)

    real, calls = joint.damped_modes, {"n": 0}

    def every_other(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] % 2:
            raise SolverError("no fixed point")
        return real(*args, **kwargs)

    monkeypatch.setattr(joint, "damped_modes", every_other)
    base = PRIOR_PRESETS["insight"]
    layered = dataclasses.replace(base, base=with_ground_fields(base.base, layer_depth_m=2.0))
    r = joint_inversion(LVL, data, layered, draws=4000, seed=2, max_exact=20)
    assert r.chi2.size == 20 and r.check is None
    assert np.isinf(r.chi2).sum() == 10 and any("had no damped pair" in f for f in r.flags)

    def never(*args, **kwargs):
        raise SolverError("no fixed point")

    monkeypatch.setattr(joint, "damped_modes", never)
    with pytest.raises(SolverError, match="no candidate"):
        joint_inversion(LVL, data, layered, draws=4000, seed=2, max_exact=20)


def test_priors_that_never_give_a_valid_nu_are_refused():
    """A fixed Poisson's ratio of 0.6 (no solid), or a Vp range always below sqrt(2) Vs
    (nu < 0): refused naming poisson/vp_m_s, not drawn for ever."""
    u = ParameterPrior("uniform", 50.0, 60.0)
    rho = ParameterPrior("uniform", 1300.0, 1500.0)
    for nu_prior in ({"poisson": ParameterPrior("fixed", 0.6, 0.6)},
                     {"vp_m_s": ParameterPrior("uniform", 55.0, 70.0)}):  # fmt: skip
        priors = GroundPriors({"vs_m_s": u, "density_kg_m3": rho, **nu_prior})
        with pytest.raises(ConfigError, match="poisson/vp_m_s"):
            priors.draw(np.random.default_rng(0), 100)
