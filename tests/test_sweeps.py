"""Sensitivity studies of Figs. 12 and 16."""

import dataclasses

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.model import (
    SWEEP_PARAMETERS,
    default_sweep_values,
    eigenmodes,
    get_preset,
    mass_matrix,
    mode_count_range,
    stiffness_matrix,
    sweep,
    swept_config,
)


@pytest.fixture(scope="module")
def fig12():
    return get_preset("fig12").config


def test_fig12a_frequencies_fall_with_mass(fig12):
    """Fig. 12a: both horizontal frequencies decrease as the mass grows (5-12 kg)."""
    s = sweep(fig12, "mass", n=15)
    assert np.all(np.diff(s.horizontal_hz, axis=0) < 0)


def test_mass_scaling_is_close_to_inverse_square_root(fig12):
    """The legs' 0.16 kg stays fixed, so f ~ M^-1/2 holds to about 1 % over 5-12 kg."""
    s = sweep(fig12, "mass", [5.0, 12.0])
    ratio = s.horizontal_hz[0] / s.horizontal_hz[1]
    assert ratio == pytest.approx([np.sqrt(12 / 5)] * 2, rel=0.015)


def test_fig12b_frequencies_fall_with_leg_length(fig12):
    """Fig. 12b: both decrease as the legs extend (softer kh_p, longer lever on C_g)."""
    s = sweep(fig12, "leg-length", n=15)
    assert np.all(np.diff(s.horizontal_hz, axis=0) < 0)


def test_fig16_kh_g_and_c_g_raise_the_frequencies(fig12):
    """Fig. 16: an increase of kh_g or C_g considerably increases both frequencies."""
    for param in ("kh_g", "c_g"):
        s = sweep(fig12, param, n=25)
        h = s.horizontal_hz
        assert np.all(np.diff(h[:, 0]) > -1e-9), param
        assert h[-1, 0] > 2 * h[0, 0], param


def test_fig16_kv_g_has_no_effect_as_in_the_paper(fig12):
    """Fig. 16 and Sect. 5.1: no effect of kv_g over six decades.  With the CoG in the
    attachment plane (the default) the Fig. 12 pair moves by < 0.1 % over 1e4-1e10 N/m.  With
    the CoG 3 cm above it the rocking modes veer with the pair near 1e6 N/m: the pair then
    moves by more than 5 % and the sweep flags the step where the horizontal character passes
    to the other branch."""
    grid = np.geomspace(1e4, 1e10, 25)
    h = sweep(fig12, "kv_g", grid).horizontal_hz
    assert np.ptp(h, axis=0).max() / h.min() < 1e-3
    high = sweep(dataclasses.replace(fig12, cg_height_m=0.03), "kv_g", grid)
    assert np.ptp(high.horizontal_hz[:, 0]) / high.horizontal_hz[:, 0].max() > 0.05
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


def _excess_jump_hz(config, parameter, values):
    s = sweep(config, parameter, values)
    x = np.log(values) if SWEEP_PARAMETERS[parameter][3] else np.asarray(values)
    d = np.abs(_own_change(config, parameter, values))
    allowed = 1.5 * np.maximum(d[:-1], d[1:]) * np.diff(x)[:, None]
    return s, float(np.max(np.abs(np.diff(s.horizontal_hz, axis=0)) - allowed))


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
    attachment plane), no step is flagged as a branch switch, and the symmetric pair stays a
    pair (split < 6 %, the scale of Table 2's rocking-inertia difference)."""
    s, excess = _excess_jump_hz(get_preset(name).config, parameter, _FINE[parameter])
    assert excess < 0.1
    assert not s.branch_switch.any()
    assert np.max(s.horizontal_hz[:, 1] / s.horizontal_hz[:, 0] - 1) < 0.06


@pytest.mark.parametrize("parameter", ["kh_g", "c_g"])
def test_a_veering_pair_stays_a_pair_and_its_branch_switch_is_flagged(fig12, parameter):
    """With the CoG 3 cm above the attachment plane translation and rocking hybridise: the
    pair is still taken from one branch (split < 6 %; ranking by share alone mixed the two
    coupled systems, 17-19 %), and the one step where the horizontal character passes to the
    other branch is flagged, and detected by the derivative check as well."""
    high = dataclasses.replace(fig12, cg_height_m=0.03)
    s, excess = _excess_jump_hz(high, parameter, _FINE[parameter][::4])
    assert np.max(s.horizontal_hz[:, 1] / s.horizontal_hz[:, 0] - 1) < 0.06
    assert s.branch_switch.sum() == 1 and excess > 3.0


def test_fig12_pair_at_stiff_ground_torque_comes_from_one_branch(fig12):
    """The case of a 7.6 Hz split (40.78 / 48.37 Hz, one mode from each coupled system) with
    the CoG 3 cm up and C_g = 1e6 N m/rad: the pair is now 48.37 / 49.53 Hz, the upper
    branch of both systems."""
    m = eigenmodes(dataclasses.replace(fig12, cg_height_m=0.03, c_g=1e6))
    f = m.horizontal_frequencies_hz
    assert f == pytest.approx([48.37, 49.53], abs=0.01)
    assert f[1] / f[0] - 1 < 0.03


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
    assert len(d["values"]) == len(d["horizontal_hz"]) == 3


def test_sweep_result_protocol(fig12):
    import json

    import matplotlib.pyplot as plt

    from seislvl.model import Result

    s = sweep(fig12, "c_g", n=3)
    assert isinstance(s, Result)
    assert json.loads(json.dumps(s.to_dict())) == s.to_dict()
    assert str(s) == s.format_text() and len(s.format_text().splitlines()) == 4
    ax = s.plot()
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
    ax = r.plot()
    assert ax.get_xscale() == "log" and len(ax.patches) == 1
    plt.close(ax.figure)
    none = ModeCountRange("kv_g", 50.0, 30, None, None)
    assert not none.found and "nowhere" in str(none) and none.to_dict()["lower"] is None
    plt.close(none.plot().figure)
