"""Property-based checks: random valid configurations keep the physics; invalid ones raise
the package's own error."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from seislvl.errors import ConfigError
from seislvl.model import (
    LEG_LENGTH_MAX_M,
    LEG_LENGTH_MIN_M,
    LVLConfig,
    constraint_matrix,
    eigenmodes,
    mass_matrix,
    stiffness_matrix,
)

lengths = st.floats(LEG_LENGTH_MIN_M, LEG_LENGTH_MAX_M)
stiff = st.one_of(st.just(0.0), st.floats(1e2, 1e9), st.just(math.inf))
positive_stiff = st.floats(1e3, 1e9)
triple = st.tuples


@st.composite
def valid_configs(draw):
    mass = draw(st.floats(4.0, 15.0))
    scale = mass / 9.082
    return LVLConfig(
        total_mass_kg=mass,
        total_inertia_kg_m2=tuple(
            tuple(scale * x for x in row)
            for row in ((0.237, -0.012, -0.002), (-0.012, 0.244, -0.001), (-0.002, -0.001, 0.108))
        ),
        leg_lengths_m=draw(triple(lengths, lengths, lengths)),
        cg_height_m=draw(st.floats(-0.05, 0.1)),
        kv_p=draw(triple(positive_stiff, positive_stiff, positive_stiff)),
        kv_g=draw(triple(stiff, stiff, stiff)),
        kh_g=draw(triple(stiff, stiff, stiff)),
        c_g=draw(triple(stiff, stiff, stiff)),
        q=draw(st.floats(1.0, 1e3)),
    )


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(valid_configs())
def test_random_valid_configs_keep_the_physics(config):
    m, k = mass_matrix(config), stiffness_matrix(config)
    assert np.array_equal(m, m.T)
    assert np.allclose(k, k.T, rtol=0, atol=1e-9 * max(np.abs(k).max(), 1.0))
    assert np.all(np.isfinite(k))
    modes = eigenmodes(config)
    f = modes.frequencies_hz
    assert np.all(np.isfinite(f)) and np.all(f >= 0)
    assert len(modes) == 21 - np.linalg.matrix_rank(constraint_matrix(config))
    assert len(modes.labels) == len(modes)


@settings(max_examples=60, deadline=None)
@given(
    field=st.sampled_from(["kv_p", "kh_p", "kr_p", "kv_g", "kh_g", "c_g"]),
    value=st.one_of(st.floats(max_value=-1e-300), st.just(math.nan), st.just(-math.inf)),
    leg=st.integers(0, 2),
)
def test_random_invalid_stiffness_raises_config_error(field, value, leg):
    values = [1e5, 1e5, 1e5]
    values[leg] = value
    try:
        LVLConfig(**{field: tuple(values)})
    except ConfigError as exc:
        assert exc.field == f"{field}[{leg}]"
    else:
        raise AssertionError("no ConfigError")


@settings(max_examples=60, deadline=None)
@given(
    length=st.one_of(
        st.floats(max_value=LEG_LENGTH_MIN_M - 1e-6),
        st.floats(min_value=LEG_LENGTH_MAX_M + 1e-6),
        st.just(math.nan),
    ),
)
def test_random_invalid_leg_length_raises_config_error(length):
    try:
        LVLConfig(leg_lengths_m=(0.1, length, 0.1))
    except ConfigError as exc:
        assert exc.field == "leg_lengths_m[1]"
    else:
        raise AssertionError("no ConfigError")


@settings(max_examples=40, deadline=None)
@given(mass=st.one_of(st.floats(max_value=0.15), st.just(math.nan), st.just(math.inf)))
def test_random_invalid_mass_raises_config_error(mass):
    try:
        LVLConfig(total_mass_kg=mass)
    except ConfigError as exc:  # positive but lighter than the legs: both fields named
        legs = math.isfinite(mass) and mass >= 1e-3  # below 1 g: out of the physical range
        assert exc.field == ("total_mass_kg/leg_masses_kg" if legs else "total_mass_kg")
    else:
        raise AssertionError("no ConfigError")


@settings(max_examples=40, deadline=None)
@given(
    a=st.floats(-1.0, 1.0),
    b=st.floats(-1.0, 1.0),
    c=st.floats(-1.0, 1.0),
    d=st.floats(-1.0, 1.0),
)
def test_random_inertia_is_accepted_or_rejected_cleanly(a, b, c, d):
    inertia = ((a, b, 0.0), (b, c, 0.0), (0.0, 0.0, d))
    try:
        config = LVLConfig(total_inertia_kg_m2=inertia)
    except ConfigError as exc:  # not positive definite, or not once the legs are removed
        assert exc.field in ("total_inertia_kg_m2", "total_inertia_kg_m2/leg_masses_kg")
        if exc.field.endswith("leg_masses_kg"):  # the total passed its own check
            assert np.linalg.eigvalsh(np.array(inertia)).min() >= -1e-12
    else:
        assert np.linalg.eigvalsh(config.inertia_matrix).min() > 0


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(valid_configs(), st.sampled_from(["rigid", "feet"]))
def test_random_configs_transfer_functions_agree_and_stay_finite(config, inputs):
    """Modal expansion and direct solve agree for random configurations (rigid links and
    zero stiffnesses included).  For assemblies the ground barely holds (e.g. one foot with
    kh_g = 100 N/m and nothing else) the small response is a cancellation of large rigid-body
    terms in the modal sum, which then keeps about 6 digits, hence 1e-5 here against the
    1e-8 of the presets (tests/test_transfer.py)."""
    from seislvl.frequency import frequency_response

    f = np.array([3.0, 17.0, 41.0, 95.0])
    a = frequency_response(config, f, inputs=inputs)
    b = frequency_response(config, f, inputs=inputs, method="direct")
    assert np.all(np.isfinite(a.values))
    scale = np.abs(b.values).max()
    assert np.abs(a.values - b.values).max() <= 1e-5 * scale


@settings(max_examples=50, deadline=None)
@given(e=st.floats(1e5, 1e10), nu=st.floats(0.0, 0.499), a=st.floats(0.005, 0.1))
def test_poulos_davis_round_trip_for_random_grounds(e, nu, a):
    """Eq. 17 and its inverse are consistent for any half-space with 0 <= nu < 0.5."""
    from seislvl.ground import moduli_from_plate, plate_stiffness

    p = plate_stiffness(e, nu, radius_m=a)
    m = moduli_from_plate(p.kh_n_m, p.c_n_m_rad, radius_m=a)
    assert m.nu == pytest.approx(nu, abs=1e-6)
    assert m.youngs_modulus_pa == pytest.approx(e, rel=1e-6)


@settings(max_examples=50, deadline=None)
@given(nu=st.one_of(st.floats(max_value=-1.0), st.floats(min_value=0.5), st.just(math.nan)))
def test_random_invalid_poisson_ratio_raises(nu):
    from seislvl.ground import plate_stiffness

    try:
        plate_stiffness(1e7, nu)
    except ConfigError as exc:
        assert exc.field == "nu"
    else:
        raise AssertionError("no ConfigError")


@settings(max_examples=30, deadline=None)
@given(kh=st.floats(1e4, 1e7), cg=st.floats(1e2, 1e6), kv=st.floats(1e5, 1e8))
def test_batched_forward_model_never_crashes_and_stays_positive(kh, cg, kv):
    from seislvl.ground import horizontal_frequencies
    from seislvl.model import get_preset

    f = horizontal_frequencies(get_preset("fig13").config, kh_g=[kh], c_g=[cg], kv_g=[kv])
    assert np.all(np.isfinite(f)) and np.all(f > 0) and f[0, 0] <= f[0, 1]
