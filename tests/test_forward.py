"""Batched forward model: exact agreement with the 21-DOF solver, mode identity, errors."""

import dataclasses

import numpy as np
import pytest

from seislvl.config import LVLConfig
from seislvl.errors import ConfigError
from seislvl.forward import forward_geometry, horizontal_frequencies
from seislvl.modes import eigenmodes
from seislvl.presets import PRESETS


def _reference(c, kh, cg, kv):
    """Reference frequencies, the share margin between the 2nd and 3rd most horizontal
    modes, and the reference's own relative round-off on a frequency,
    ~ eps * lambda_max / lambda (dense eigh on the 21 x 21 problem)."""
    m = eigenmodes(dataclasses.replace(c, kh_g=tuple(kh), c_g=tuple(cg), kv_g=tuple(kv)))
    share = np.sort(m.platform_horizontal_share)[::-1]
    f = m.horizontal_frequencies_hz
    roundoff = 50 * np.finfo(float).eps * (m.frequencies_hz.max() / f.min()) ** 2
    return f, share[1] - share[2], roundoff


@pytest.mark.parametrize("name", ["fig13", "fig14", "table1-2", "mars-nominal"])
def test_matches_the_single_configuration_solver(name):
    """Random per-foot ground parameters over the default prior ranges: the batched solver
    equals eigenmodes(...).horizontal_frequencies_hz to 1e-9 relative.  The only exceptions
    allowed are near-ties where the second and third modes have almost the same horizontal
    share (< 0.03 apart): there the 'horizontal pair' is not well defined.  Where a stiff
    ground torque puts leg tilt modes near 10 kHz, the tolerance widens to the reference's
    own round-off."""
    c = PRESETS[name].config
    rng = np.random.default_rng(11)
    n = 150
    kh = 10 ** rng.uniform(4, 7, (n, 3))
    cg = 10 ** rng.uniform(2, 6, (n, 3))
    kv = 10 ** rng.uniform(5, 8, (n, 3))
    f = horizontal_frequencies(forward_geometry(c), kh, cg, kv)
    mismatches = 0
    for i in range(n):
        ref, margin, roundoff = _reference(c, kh[i], cg[i], kv[i])
        if np.abs(f[i] / ref - 1).max() > max(1e-9, roundoff):
            mismatches += 1
            assert margin < 0.03
    assert mismatches <= 2


def test_shared_parameters_and_scalar_kv(fig13):
    rng = np.random.default_rng(5)
    kh, cg = 10 ** rng.uniform(4, 7, 60), 10 ** rng.uniform(2, 6, 60)
    f = horizontal_frequencies(fig13, kh, cg, 1e7)
    for i in range(60):
        ref, _, roundoff = _reference(fig13, [kh[i]] * 3, [cg[i]] * 3, [1e7] * 3)
        assert f[i] == pytest.approx(ref, rel=max(1e-9, roundoff))


def test_preset_values(fig13):
    f = horizontal_frequencies(fig13, [3.15e5], [3.7e4], [1e7])
    assert f[0] == pytest.approx(eigenmodes(fig13).horizontal_frequencies_hz, rel=1e-10)


def test_errors(fig13):
    with pytest.raises(ConfigError, match="kh_g"):
        horizontal_frequencies(fig13, [-1.0], [1e3], [1e7])
    with pytest.raises(ConfigError, match="c_g"):
        horizontal_frequencies(fig13, [1e5, 1e5], [1e3], [1e7])
    with pytest.raises(ConfigError, match="kv_g"):
        horizontal_frequencies(fig13, [1e5], [1e3], [np.inf])
    with pytest.raises(ConfigError, match="kr_p"):
        forward_geometry(LVLConfig(kr_p=1e3))
    with pytest.raises(ConfigError, match="kv_p"):
        forward_geometry(LVLConfig(kv_p=np.inf))


def test_directions_match_the_single_configuration_solver():
    """Mode azimuths (for the per-foot inversion) equal Modes.direction_deg, modulo 180."""
    from seislvl.forward import horizontal_modes

    c = PRESETS["fig14"].config
    rng = np.random.default_rng(2)
    kh, cg = 10 ** rng.uniform(4.5, 6.5, (40, 3)), 10 ** rng.uniform(3, 5, (40, 3))
    res = horizontal_modes(c, kh, cg, 5.5e5)
    for i in range(40):
        m = eigenmodes(dataclasses.replace(c, kh_g=tuple(kh[i]), c_g=tuple(cg[i])))
        j = list(m.horizontal_pair())
        d = np.abs(res.direction_deg[i] - m.direction_deg[j])
        assert np.all(np.minimum(d, 180 - d) < 1e-5)


def test_cluster_of_three_nearly_equal_modes_falls_back_to_the_full_solver():
    """Three modes within 0.5 % (31.50, 31.66, 31.66 Hz): the compiled solver flags the draw
    and the 21-DOF solver answers it."""
    from seislvl.forward import horizontal_modes

    c = PRESETS["table1-5"].config
    kh, cg, kv = 138755.26617518, 36193.62674437, 121834.1090358
    res = horizontal_modes(c, [kh], [cg], [kv])
    ref, _, _ = _reference(c, [kh] * 3, [cg] * 3, [kv] * 3)
    assert res.freq_hz[0] == pytest.approx(ref, rel=1e-9)
    assert res.n_fallback == 1
