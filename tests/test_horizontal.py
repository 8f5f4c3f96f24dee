"""The horizontal resonances as a horizontal sensor sees them: share, peak, margin and flags
(seislvl.model.horizontal), checked against the transfer function of Eq. 14, analytic limits
and sum rules."""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from seislvl.errors import ConfigError
from seislvl.frequency import frequency_response
from seislvl.frequency.transfer import ground_forcing, point_output_operator
from seislvl.model import (
    AMBIGUITY_RATIO,
    eigenmodes,
    get_preset,
    horizontal_pair_indices,
    lvl_bodies,
)
from seislvl.model.horizontal import share_along

ISOTROPIC = ((0.24, 0.0, 0.0), (0.0, 0.24, 0.0), (0.0, 0.0, 0.108))


def _gain_along(config, az_deg, freq_hz):
    """|platform translation / rigid ground translation| along ``az_deg`` at the platform's
    own centre of gravity (where the rule's shares are taken), Eq. 14."""
    a = math.radians(az_deg)
    n = np.array([math.cos(a), math.sin(a), 0.0])
    op = point_output_operator(config, lvl_bodies(config).platform_cg_m[None, :], n[None, :])
    h = frequency_response(config, freq_hz, outputs=op).values[0]  # (3 inputs, n_freq)
    return np.abs(n @ h)


def test_series_law_gives_the_ground_share_and_the_resonant_gain(series_tripod):
    """Rigid vertical links, CoG in the attachment plane and near-massless legs: each leg is
    three compliances in series (1/kh_p + 1/kh_g + L^2/C_g), so a horizontal mode's strain
    energy in the ground is the ground's part of the compliance, and its resonant gain is
    Q / that share (a hysteretic single degree of freedom).  The model's ground share agrees
    to 1e-4 and Q x peak_per_q with the transfer function's maximum to 1 %."""
    from conftest import SERIES

    c = dataclasses.replace(series_tripod, q=50.0)
    length, kh_p, kh_g, c_g = (SERIES[k] for k in ("length", "kh_p", "kh_g", "c_g"))
    compliance = 1 / kh_p + 1 / kh_g + length**2 / c_g
    ground = (1 / kh_g + length**2 / c_g) / compliance
    m = eigenmodes(c)
    i, j = m.horizontal_pair()
    assert m.ground_share[[i, j]] == pytest.approx([ground, ground], rel=1e-4)
    f0 = m.frequencies_hz[i]
    grid = np.linspace(0.97 * f0, 1.03 * f0, 6001)
    peak = c.q * m.peak_per_q(0.0)
    assert _gain_along(c, 0.0, grid).max() == pytest.approx(max(peak[i], peak[j]), rel=0.01)
    assert max(peak[i], peak[j]) == pytest.approx(c.q / ground, rel=1e-3)


@pytest.mark.parametrize("name", ["fig13", "fig15", "mars-nominal"])
def test_peak_per_q_predicts_the_transfer_function_of_each_resonance(name):
    """For each of the pair, Q x peak_per_q along its azimuth is within 3 % of the maximum of
    the transfer function there (the other modes' tails make the difference)."""
    c = get_preset(name).config
    m = eigenmodes(c)
    for k in m.horizontal_pair():
        az = m.direction_deg[k]
        f0 = m.frequencies_hz[k]
        gain = _gain_along(c, az, np.linspace(0.95 * f0, 1.05 * f0, 2001)).max()
        assert c.q * m.peak_per_q(az)[k] == pytest.approx(gain, rel=0.03), name


@pytest.mark.parametrize("name", ["fig13", "fig14"])
def test_participation_sum_rule_and_ground_forcing(name):
    """Two identities of the mass-normalised modes: the participations in a rigid translation
    sum in square to the total mass (completeness, sum_k (phi_k^T M r)^2 = r^T M r), and
    omega_k^2 Gamma_k equals the ground's forcing of the mode by that translation,
    phi_k^T F r (the structure's own springs do not strain under a rigid translation).  The
    shares along any axis sum to 1."""
    c = get_preset(name).config
    m = eigenmodes(c)
    gamma = m.participation()
    assert (gamma**2).sum(axis=1) == pytest.approx([c.total_mass_kg] * 2, rel=1e-10)
    lam = (2 * np.pi * m.frequencies_hz) ** 2
    forcing = m.shapes.T @ ground_forcing(c) @ np.tile(np.eye(3), (3, 1))  # (modes, xyz)
    np.testing.assert_allclose(lam * gamma, forcing[:, :2].T, rtol=1e-8, atol=1e-9 * lam.max())
    h, mh = m.horizontal_shares()
    for az in (0.0, 33.0, 120.0):
        assert share_along(h, mh, az).sum() == pytest.approx(1.0, abs=1e-12)


def test_pair_errors_and_protocol(fig13):
    import json

    import matplotlib.pyplot as plt

    m = eigenmodes(fig13)
    h, mh = m.horizontal_shares()
    with pytest.raises(ConfigError, match="modes"):
        horizontal_pair_indices(m.frequencies_hz[:1], h[:, :1], mh[:, :1])
    with pytest.raises(ConfigError, match="gamma"):
        horizontal_pair_indices(m.frequencies_hz, h, mh, gamma=h[:, :3])
    with pytest.raises(ConfigError, match="ground_share"):
        horizontal_pair_indices(m.frequencies_hz, h, mh, ground_share=np.ones(3))
    pair = m.horizontal_resonances()
    d = pair.to_dict()
    assert json.loads(json.dumps(d, allow_nan=False)) == d
    assert d["indices"] == list(pair) and d["margin"] == [[None, None], [None, None]]
    assert str(pair) == pair.format_text() and "no other mode" in str(pair)
    ax = pair.plot().ax
    assert ax.get_ylabel() == "runner-up / resonance"
    plt.close(ax.figure)


def _draws(rng, n, kv_ranged):
    kh = 10 ** rng.uniform(4, 7, (n, 3))
    cg = 10 ** rng.uniform(2, 6, (n, 3))
    kv = 10 ** rng.uniform(5, 8, (n, 3)) if kv_ranged else None
    return kh, cg, kv


@pytest.mark.slow
@pytest.mark.parametrize("name", ["fig13", "fig14", "fig15"])
def test_no_unflagged_pick_is_dominated_by_another_peak(name):
    """1,000 per-foot draws per geometry over the inversion's priors (kh_g 1e4-1e7 N/m,
    C_g 1e2-1e6 N m/rad per foot; kv_g the preset's for half, 1e5-1e8 N/m for the other).
    Along the axes the rule uses (the first resonance along its azimuth, the second across
    it) the transfer function of Eq. 14 near every mode (its largest gain within 0.2 % of the
    mode's frequency) and the share are compared with the pick's.  No pick left unflagged has
    another mode that clearly dominates it (a peak more than 1.5 times higher with a share
    more than 1.3 times larger), nor one that reaches three quarters of it in both peak and
    share (the nearest-frequency tie-break left picks with another mode higher in both).  The
    flag is common where the feet differ: three resonances carry horizontal motion."""
    base = get_preset(name).config
    rng = np.random.default_rng(17)
    checked = ambiguous = 0
    for half in (False, True):
        kh, cg, kv = _draws(rng, 500, half)
        for i in range(500):
            c = dataclasses.replace(
                base,
                kh_g=tuple(kh[i]),
                c_g=tuple(cg[i]),
                kv_g=base.kv_g if kv is None else tuple(kv[i]),
            )
            m = eigenmodes(c)
            pair = m.horizontal_resonances()
            ambiguous += pair.ambiguous
            if pair.ambiguous:
                continue
            f = m.frequencies_hz
            near = np.concatenate([fk * np.linspace(0.998, 1.002, 5) for fk in f])
            h, mh = m.horizontal_shares()
            p = pair.first
            for k in pair:
                az = math.degrees(math.atan2(h[1, p], h[0, p])) + (0.0 if k == p else 90.0)
                gain = _gain_along(c, az, near).reshape(f.size, 5).max(axis=1)
                share = share_along(h, mh, az)
                for j in (j for j in range(f.size) if j not in pair):
                    assert not (gain[j] > 1.5 * gain[k] and share[j] > 1.3 * share[k]), (i, j)
                    assert min(gain[j] / gain[k], share[j] / share[k]) < 0.75, (i, k, j)
                checked += 1
    assert checked == 2 * (1000 - ambiguous)
    assert 0.3 < ambiguous / 1000 < 0.9


def _rotate(v, deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


@st.composite
def synthetic_modes(draw):
    """Random modes: frequencies, platform translations, masses, participations, losses."""
    n = draw(st.integers(3, 8))
    f = np.sort(np.array(draw(st.lists(st.floats(1.0, 100.0), min_size=n, max_size=n))))
    elements = st.floats(-1.0, 1.0)
    h = np.array(draw(st.lists(elements, min_size=2 * n, max_size=2 * n))).reshape(2, n)
    mass = draw(st.floats(0.5, 10.0))
    leg = np.array(draw(st.lists(elements, min_size=2 * n, max_size=2 * n))).reshape(2, n)
    eps = np.array(draw(st.lists(st.floats(0.05, 1.0), min_size=n, max_size=n)))
    return f, h, mass * h, mass * h + 0.1 * leg, eps


@settings(max_examples=150, deadline=None)
@given(synthetic_modes(), st.floats(-180.0, 180.0), st.floats(0.01, 1.0))
def test_the_rule_depends_on_neither_the_frame_nor_q(modes, angle, scale):
    """Turning every horizontal vector by the same angle (a sensor frame turned about the
    vertical) and scaling every mode's ground share alike (a different Q) leave the pair, its
    margin and its flags unchanged; the margin is a pair of non-negative fractions, and the
    pair is ambiguous exactly where a runner-up is within a factor of 2 in both."""
    f, h, mh, gamma, eps = modes
    assume(np.all(np.linalg.norm(h, axis=0) >= 1e-3) and np.min(np.diff(f)) >= 1e-6 * f.max())
    ref = horizontal_pair_indices(f, h, mh, gamma, eps)
    turned = horizontal_pair_indices(
        f, _rotate(h, angle), _rotate(mh, angle), _rotate(gamma, angle), scale * eps
    )
    s = (h * mh).sum(axis=0)
    top = np.sort(s)[::-1]
    assume(not (top[0] > 0 and (top[0] - top[1]) / top[0] < 1e-6))  # a tie: either is the rule's
    assert turned.indices == ref.indices
    np.testing.assert_allclose(turned.margin, ref.margin, rtol=1e-9, atol=1e-12)
    assert turned.ambiguous == ref.ambiguous
    m = ref.margin[~np.isnan(ref.margin[:, 0])]
    assert np.all(m >= 0)
    assert ref.ambiguous == bool(np.any(np.min(m, axis=1) >= AMBIGUITY_RATIO))


def test_a_margin_just_below_the_limit_reads_below_it():
    """fig14 with the CoG 6 mm up: mode 3's runner-up (mode 2) has 0.4996 of its peak, below
    the ambiguity limit; printed rounded down (0.499), not as the 0.500 that reads as the limit
    reached."""
    c = dataclasses.replace(get_preset("fig14").config, cg_height_m=0.006)
    pair = eigenmodes(c).horizontal_resonances()
    share, peak = pair.margin[1]
    assert pair.runner_up[1] == 1 and 0.499 < peak < AMBIGUITY_RATIO < share
    assert "runner-up mode 2: 0.549 of its share, 0.499 of its peak" in pair.format_text()


def test_the_reason_states_only_fractions_that_make_the_pair_ambiguous():
    """With no horizontal ground (kh_g = C_g = 0) the zero-frequency modes are degenerate with
    the pair: the reason says so, and quotes no runner-up's fraction below the limit as "a third
    resonance within a factor of 2"."""
    c = dataclasses.replace(get_preset("fig14").config, kh_g=0.0, c_g=0.0)
    pair = eigenmodes(c).horizontal_resonances()
    assert pair.ambiguous and "degenerate with a mode of the pair" in pair.reason
    below = [
        r
        for (share, peak), r in zip(pair.margin, pair.runner_up, strict=True)
        if r >= 0 and min(share, peak) < AMBIGUITY_RATIO
    ]
    assert below and set(below) <= set(pair.extra)  # in extra, as degenerate twins only
    for r in below:
        assert f"mode {r + 1} reaches" not in pair.reason


@settings(max_examples=60, deadline=None)
@given(
    synthetic_modes(),
    st.sampled_from(["freq_hz", "h", "mh", "gamma", "ground_share"]),
    st.sampled_from([math.nan, math.inf, -1.0, 2.0]),
)
def test_bad_mode_data_is_refused_with_the_field(modes, field, value):
    """A non-finite entry, an unsorted or negative frequency, or a ground share outside 0-1
    is refused with a ConfigError naming the array, never passed on to an argmax."""
    f, h, mh, gamma, eps = (np.array(x, dtype=float) for x in modes)
    arrays = {"freq_hz": f, "h": h, "mh": mh, "gamma": gamma, "ground_share": eps}
    target = arrays[field]
    if field in ("h", "mh", "gamma") and math.isfinite(value):
        return  # any finite vector component is valid
    if field == "freq_hz" and value == 2.0:
        target[0] = target[-1] + 2.0  # unsorted
    else:
        target.flat[0] = value
    with pytest.raises(ConfigError, match=field):
        horizontal_pair_indices(f, h, mh, gamma, eps)


def test_link_modes_refuse_bad_stiffnesses(fig13):
    from seislvl.model import mass_matrix
    from seislvl.model.matrices import link_rows
    from seislvl.model.modes import solve_link_modes

    rows, m = link_rows(fig13), mass_matrix(fig13)
    with pytest.raises(ConfigError, match="weights"):
        solve_link_modes(m, rows, np.full(rows.shape[0], -1.0), names=tuple("x" * 21))
    with pytest.raises(ConfigError, match="rows/weights"):
        solve_link_modes(m, rows, np.ones(3), names=tuple("x" * 21))
