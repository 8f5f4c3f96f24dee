"""Sensitivity studies of Figs. 12 and 16."""

import dataclasses

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.model import (
    SWEEP_PARAMETERS,
    eigenmodes,
    get_preset,
    mass_matrix,
    mode_count_range,
    stiffness_matrix,
    sweep,
)
from seislvl.model.sweeps import default_sweep_values, swept_config


@pytest.fixture(scope="module")
def fig12():
    return get_preset("fig12").config


def test_fig12a_frequencies_fall_with_mass(fig12):
    """Fig. 12a: both horizontal frequencies decrease as the mass grows (5-12 kg)."""
    s = sweep(fig12, "mass", n=15)
    assert np.all(np.diff(s.horizontal_frequencies_hz, axis=0) < 0)


def test_mass_scaling_is_close_to_inverse_square_root(fig12):
    """The legs' 0.16 kg stays fixed, so f ~ M^-1/2 holds to about 1 % over 5-12 kg."""
    s = sweep(fig12, "mass", [5.0, 12.0])
    ratio = s.horizontal_frequencies_hz[0] / s.horizontal_frequencies_hz[1]
    assert ratio == pytest.approx([np.sqrt(12 / 5)] * 2, rel=0.015)


def test_fig12b_frequencies_fall_with_leg_length(fig12):
    """Fig. 12b: both decrease as the legs extend (softer kh_p, longer lever on C_g)."""
    s = sweep(fig12, "leg-length", n=15)
    assert np.all(np.diff(s.horizontal_frequencies_hz, axis=0) < 0)


def test_fig16_kh_g_and_c_g_raise_the_frequencies(fig12):
    """Fig. 16: an increase of kh_g or C_g considerably increases both frequencies."""
    for param in ("kh_g", "c_g"):
        s = sweep(fig12, param, n=25)
        h = s.horizontal_frequencies_hz
        assert np.all(np.diff(h[:, 0]) > -1e-9), param
        assert h[-1, 0] > 2 * h[0, 0], param


def test_fig16_kv_g_has_no_effect_as_in_the_paper(fig12):
    """Fig. 16 and Sect. 5.1: no effect of kv_g over six decades.  With the CoG in the
    attachment plane (the default) the Fig. 12 pair moves by < 0.1 % over 1e4-1e10 N/m.  With
    the CoG 3 cm above it the rocking modes veer with the pair near 1e6 N/m: the pair then
    moves by more than 5 % and the sweep flags the step where the horizontal character passes
    to the other branch."""
    grid = np.geomspace(1e4, 1e10, 25)
    h = sweep(fig12, "kv_g", grid).horizontal_frequencies_hz
    assert np.ptp(h, axis=0).max() / h.min() < 1e-3
    high = sweep(dataclasses.replace(fig12, cg_height_m=0.03), "kv_g", grid)
    low_mode = high.horizontal_frequencies_hz[:, 0]
    assert np.ptp(low_mode) / low_mode.max() > 0.05
    assert high.branch_switch.sum() == 1


def _own_change(config, parameter, values):
    """Each reported horizontal frequency's own derivative (Hellmann-Feynman:
    d(omega^2)/dp = phi^T (dK/dp - omega^2 dM/dp) phi with mass-normalised phi, the matrix
    derivatives by central differences), per unit of the grid coordinate (log p for the
    stiffnesses)."""
    log = SWEEP_PARAMETERS[parameter][3]
    out = []
    for v in values:
        c = swept_config(config, parameter, v)
        m = eigenmodes(c)
        pair = list(m.horizontal_pair())
        dv = 1e-4 * (v if log else 1.0)
        cp, cm = swept_config(config, parameter, v + dv), swept_config(config, parameter, v - dv)
        dk = (stiffness_matrix(cp) - stiffness_matrix(cm)) / (2 * dv)
        dm = (mass_matrix(cp) - mass_matrix(cm)) / (2 * dv)
        phi, f = m.shapes[:, pair], m.frequencies_hz[pair]
        lam = (2 * np.pi * f) ** 2
        dlam = np.einsum("di,de,ei->i", phi, dk, phi) - lam * np.einsum("di,de,ei->i", phi, dm, phi)
        out.append(dlam / (8 * np.pi**2 * f) * (v if log else 1.0))
    return np.array(out)


def _excess_jumps_hz(config, parameter, values):
    """The sweep and, per step, how far the larger of the pair's two frequency changes
    exceeds 1.5 times what the modes' own derivatives allow, (n - 1,) [Hz]."""
    s = sweep(config, parameter, values)
    x = np.log(values) if SWEEP_PARAMETERS[parameter][3] else np.asarray(values)
    d = np.abs(_own_change(config, parameter, values))
    allowed = 1.5 * np.maximum(d[:-1], d[1:]) * np.diff(x)[:, None]
    return s, np.max(np.abs(np.diff(s.horizontal_frequencies_hz, axis=0)) - allowed, axis=1)


def _excess_jump_hz(config, parameter, values):
    s, excess = _excess_jumps_hz(config, parameter, values)
    return s, float(np.max(excess))


_FINE = {
    "kh_g": np.geomspace(1e4, 1e8, 161),
    "kv_g": np.geomspace(1e4, 1e10, 161),
    "c_g": np.geomspace(1e2, 1e7, 161),
    "mass": np.linspace(5.0, 12.0, 71),
}


@pytest.mark.parametrize("name", ["fig12", "fig13"])
@pytest.mark.parametrize("parameter", sorted(_FINE))
def test_fine_sweeps_are_continuous_branches(name, parameter):
    """A sweep is a branch, not a rank: on fine grids no step of either horizontal frequency
    exceeds 1.5 times what its own derivative allows by more than 0.1 Hz (the width of the
    avoided crossings with the rocking modes, which the pair passes where the CoG is in the
    attachment plane), and the symmetric pair stays a pair (split < 6 %, the scale of Table
    2's rocking-inertia difference).  At an avoided crossing with a rocking mode, translation
    and rocking share one axis' horizontal motion half and half: there the pair's mode on that
    axis passes from one hybrid to the other, a jump of the crossing's width (0.1-0.2 Hz) that
    the sweep locates and flags (the mean of the two matched MACs, 0.5, hid it), and at the
    jump the pair is flagged ambiguous (the two hybrids are equal in share and peak)."""
    config = get_preset(name).config
    s, excess = _excess_jump_hz(config, parameter, _FINE[parameter])
    assert excess < 0.1
    for x in (x for j in s.jumps for x in j):
        for side in (1 - 1e-8, 1 + 1e-8):
            m = eigenmodes(swept_config(config, parameter, x * side))
            assert m.horizontal_resonances().ambiguous, (name, parameter, x)
    assert np.max(s.horizontal_frequencies_hz[:, 1] / s.horizontal_frequencies_hz[:, 0] - 1) < 0.06


@pytest.mark.parametrize("parameter", ["kh_g", "c_g"])
def test_a_veering_pair_switch_is_flagged(fig12, parameter):
    """With the CoG 3 cm above the attachment plane translation and rocking hybridise into
    four resonances of comparable share: the pair is the highest peak on each axis (which
    can be one mode of each branch, split up to 19 %), every value is flagged ambiguous where
    the other branch is within a factor of 2, and every step where a frequency jumps (more
    than 0.1 Hz beyond its own derivative) is flagged as a branch switch."""
    high = dataclasses.replace(fig12, cg_height_m=0.03)
    s, excess = _excess_jumps_hz(high, parameter, _FINE[parameter][::4])
    assert excess.max() > 3.0
    jumps = np.flatnonzero(excess > 0.1)
    assert jumps.size and np.all(s.branch_switch[jumps])
    assert np.all(s.ambiguous[jumps] | s.ambiguous[jumps + 1])


def test_fig12_pair_at_stiff_ground_torque_is_the_highest_peak_on_each_axis(fig12):
    """CoG 3 cm up and C_g = 1e6 N m/rad: four modes share the horizontal motion, two per
    axis (39.66 / 48.37 Hz along 37 deg, 40.78 / 49.53 Hz along 127 deg).  The pair is the
    resonance a horizontal sensor sees highest on each axis, 48.37 / 40.78 Hz, checked on the
    transfer function of Eq. 14 (not on the modal estimate the rule uses), and flagged
    ambiguous with the two others named."""
    from seislvl.frequency import frequency_response

    c = dataclasses.replace(fig12, cg_height_m=0.03, c_g=1e6)
    m = eigenmodes(c)
    pair = m.horizontal_resonances()
    f = m.frequencies_hz
    assert f[list(pair)] == pytest.approx([40.78, 48.37], abs=0.01)
    assert pair.ambiguous and sorted(f[list(pair.extra)]) == pytest.approx([39.66, 49.53], abs=0.01)
    grid = np.linspace(35.0, 55.0, 8001)
    h = frequency_response(c, grid).values[:2, :2]
    for k in pair:
        az = np.radians(m.direction_deg[k])
        n = np.array([np.cos(az), np.sin(az)])
        gain = np.abs(np.einsum("i,ijf,j->f", n, h, n))
        assert grid[np.argmax(gain)] == pytest.approx(f[k], abs=0.05)


def test_mode_count_range_on_a_count_that_always_holds(fig12):
    r = mode_count_range(fig12, "kv_g", freq_hz=1e8, count=21, n=5)
    assert r.lower == pytest.approx(1e4) and r.upper == pytest.approx(1e12)


def test_sweep_rejects_unknown_parameter(fig12):
    with pytest.raises(ConfigError, match="parameter"):
        sweep(fig12, "stiffness")
    with pytest.raises(ConfigError):
        default_sweep_values("kh_g", n=1)
    with pytest.raises(ConfigError):
        sweep(fig12, "kh_g", [])
    with pytest.raises(ConfigError, match="leg_lengths_m"):
        swept_config(fig12, "leg-length", 0.2)


def test_sweep_to_dict(fig12):
    d = sweep(fig12, "c_g", n=3).to_dict()
    assert d["parameter"] == "c_g" and d["unit"] == "N m/rad"
    assert len(d["values"]) == len(d["horizontal_frequencies_hz"]) == 3


def test_sweep_result_protocol(fig12):
    import json

    import matplotlib.pyplot as plt

    from seislvl.model import Result

    s = sweep(fig12, "c_g", n=3)
    assert isinstance(s, Result)
    assert json.loads(json.dumps(s.to_dict())) == s.to_dict()
    assert str(s) == s.format_text() and len(s.format_text().splitlines()) == 4
    ax = s.plot().ax
    assert ax.get_xscale() == "log" and ax.get_xlabel() == "c_g [N m/rad]"
    plt.close(ax.figure)


def test_mode_count_range_result_protocol(fig12):
    import json

    import matplotlib.pyplot as plt

    from seislvl.model import ModeCountRange, Result

    r = mode_count_range(fig12, "kv_g", freq_hz=1e8, count=21, n=5)
    assert isinstance(r, Result) and r.found
    d = r.to_dict()
    assert json.loads(json.dumps(d)) == d and d["count"] == 21
    assert str(r).startswith("exactly 21 modes below 1e+08 Hz: kv_g from 1e+04 to 1e+12 N/m")
    ax = r.plot().ax
    assert ax.get_xscale() == "log" and len(ax.patches) == 1
    plt.close(ax.figure)
    none = ModeCountRange("kv_g", 50.0, 30, None, None)
    assert not none.found and "nowhere" in str(none) and none.to_dict()["lower"] is None
    plt.close(none.plot().figure)


def _pair_hz(config, parameter, value):
    m = eigenmodes(swept_config(config, parameter, value))
    return m.frequencies_hz[list(m.horizontal_pair())]


def _bisected_jump(config, parameter, a, b):
    """Bisect [a, b] to a relative 1e-9, following the half where the rule's pair changes
    more; returns the change left across that width [Hz] and where it is."""
    fa, fb = _pair_hz(config, parameter, a), _pair_hz(config, parameter, b)
    while abs(b - a) > 1e-9 * max(abs(a), abs(b)):
        mid = 0.5 * (a + b)
        fm = _pair_hz(config, parameter, mid)
        if np.abs(fm - fa).max() >= np.abs(fb - fm).max():
            b, fb = mid, fm
        else:
            a, fa = mid, fm
    return float(np.abs(fb - fa).max()), 0.5 * (a + b)


_JUMP_CASES = {
    "fig14, CoG 4-8 mm": ("fig14", {}, "cg-height", np.linspace(0.004, 0.008, 5)),
    "fig15, C_g near 1.9e5": ("fig15", {}, "c_g", np.geomspace(1.5e5, 2.5e5, 9)),
    "fig14, CoG 3 cm, kv_g near 3.6e5": (
        "fig14",
        {"cg_height_m": 0.03},
        "kv_g",
        np.geomspace(2e5, 6e5, 9),
    ),
    "one soft foot, kv_g near 4.75e5": (
        "fig13",
        {"kh_g": (3.15e5, 3.15e5, 3e4)},
        "kv_g",
        np.geomspace(2e5, 1e6, 9),
    ),
}


@pytest.mark.parametrize("case", sorted(_JUMP_CASES))
def test_every_jump_that_survives_bisection_is_flagged(case):
    """The steps where the mean of the pair's two matched MACs (0.5 when one mode stays and
    the other is replaced) hid a jump: each step is bisected to a relative 1e-9, and a change
    of the pair that keeps its size there (> 0.01 Hz) is a jump, which the sweep must flag
    and locate in the same place.  The fig14 CoG sweep's jump (34.12 -> 33.01 Hz near
    5.6 mm) came from the nearest-frequency tie-break: gated by share and chosen by peak the
    pair stays on the translation there, with no jump."""
    name, fields, parameter, grid = _JUMP_CASES[case]
    config = dataclasses.replace(get_preset(name).config, **fields)
    s = sweep(config, parameter, grid)
    found = 0
    for k in range(grid.size - 1):
        size, where = _bisected_jump(config, parameter, grid[k], grid[k + 1])
        if size > 0.01:
            found += 1
            assert s.branch_switch[k], (case, grid[k], size)
            assert any(x == pytest.approx(where, rel=1e-6) for x in s.jumps[k])
    if name == "fig14" and parameter == "cg-height":
        assert found == 0 and not s.branch_switch.any()
    else:
        assert found >= 1


def test_a_step_the_bisection_cannot_settle_is_flagged(fig12, monkeypatch):
    """A suspect step whose bisection would need more evaluations than its budget is flagged
    at its midpoint, not passed as one branch."""
    import seislvl.model.sweeps as sweeps_module

    config = dataclasses.replace(fig12, cg_height_m=0.03)
    grid = np.geomspace(1e4, 1e8, 9)
    settled = sweep(config, "kh_g", grid)
    monkeypatch.setattr(sweeps_module, "_BUDGET", 0)
    hurried = sweep(config, "kh_g", grid)
    assert settled.branch_switch.any()
    for k in np.flatnonzero(hurried.branch_switch):
        assert np.sqrt(grid[k] * grid[k + 1]) == pytest.approx(hurried.jumps[k][-1])
    assert hurried.branch_switch.sum() >= settled.branch_switch.sum()


def test_every_jump_of_a_step_is_found_whatever_the_grid():
    """fig14 (unequal legs, CoG in the attachment plane) over kv_g = 2e5-6e5 N/m: translation,
    rocking and yaw cross, and the pair jumps six times; a grid of 3 values finds the same six
    jumps as one of 41, in either direction, each at the same place."""
    config = get_preset("fig14").config
    found = []
    for grid in (np.geomspace(2e5, 6e5, 3), np.geomspace(2e5, 6e5, 41), np.geomspace(6e5, 2e5, 3)):
        s = sweep(config, "kv_g", grid)
        found.append(sorted(x for j in s.jumps for x in j))
    assert len(found[0]) == 6
    for other in found[1:]:
        np.testing.assert_allclose(other, found[0], rtol=1e-8)


def test_a_jump_and_its_return_within_one_step_needs_a_finer_grid():
    """The limit of the search, stated in Sweep: with the CoG 3 cm up on fig14, the pair leaves
    its branch near kv_g = 2.4e5 N/m for a window under 5e-4 of it wide and comes back; a step
    with both ends on the branch does not see it, a grid fine enough to sample the window
    does."""
    config = dataclasses.replace(get_preset("fig14").config, cg_height_m=0.03)
    coarse = sweep(config, "kv_g", np.geomspace(2e5, 6e5, 6))
    fine = sweep(config, "kv_g", np.geomspace(2e5, 6e5, 401))
    near = [x for j in fine.jumps for x in j if 2.3e5 < x < 2.5e5]
    assert len(near) == 2 and (near[1] - near[0]) / near[0] < 5e-4
    assert not any(2.3e5 < x < 2.5e5 for j in coarse.jumps for x in j)


def test_the_old_name_of_the_pair_still_works_and_warns(fig12):
    from seislvl.errors import SeislvlDeprecationWarning

    s = sweep(fig12, "mass", [6.0, 8.0])
    with pytest.warns(SeislvlDeprecationWarning, match="horizontal_frequencies_hz"):
        old = s.horizontal_hz
    assert old is s.horizontal_frequencies_hz
