"""LVL transfer functions (Eq. 14) with attenuation Q: limits, resonance, agreement of the
two solvers, symmetry and reciprocity."""

import dataclasses
import math

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.frequency import frequency_response
from seislvl.frequency.transfer import PLATFORM_OUTPUTS, point_output_operator
from seislvl.model import PRESETS, LVLConfig, eigenmodes, get_preset, mass_matrix, stiffness_matrix

F = np.linspace(0.05, 120.0, 3001)
ISOTROPIC = ((0.24, 0.0, 0.0), (0.0, 0.24, 0.0), (0.0, 0.0, 0.108))


@pytest.mark.parametrize("name", ["fig13", "fig14", "fig15", "mars-nominal"])
@pytest.mark.parametrize("inputs", ["rigid", "feet"])
def test_modal_and_direct_agree(name, inputs):
    c = PRESETS[name].config
    a = frequency_response(c, F, inputs=inputs)
    b = frequency_response(c, F, inputs=inputs, method="direct")
    scale = np.abs(b.values).max()
    assert np.abs(a.values - b.values).max() < 1e-8 * scale


def test_agreement_with_rigid_links_and_degenerate_modes():
    """Rigid foot-ground links (the feet follow the ground) and an exactly symmetric tripod
    (degenerate modes) are handled by both solvers alike."""
    c = LVLConfig(kv_g=math.inf, total_inertia_kg_m2=ISOTROPIC, kr_p=math.inf)
    a = frequency_response(c, F, inputs="feet")
    b = frequency_response(c, F, inputs="feet", method="direct")
    assert np.abs(a.values - b.values).max() < 1e-8 * np.abs(b.values).max()


def test_unit_gain_at_low_frequency_for_rigid_ground_motion(fig13):
    """Long-period ground motion carries the LVL along: |H| -> 1 on the diagonal, 0 off it."""
    h = frequency_response(fig13, [0.01]).values[:, :, 0]
    assert np.allclose(h[:3, :3], np.eye(3), atol=1e-6)
    assert np.abs(h[3:]).max() < 1e-6  # no rotation


def test_feet_inputs_sum_to_rigid_input(fig13):
    rigid = frequency_response(fig13, F[::50]).values
    feet = frequency_response(fig13, F[::50], inputs="feet").values
    summed = feet.reshape(6, 3, 3, -1).sum(axis=1)
    assert np.allclose(summed, rigid, rtol=1e-10, atol=1e-12)


def test_peak_at_horizontal_eigenfrequency_and_grows_with_q(fig13):
    """The X gain peaks at a horizontal mode; the hysteretic loss (1 + i/Q) on the ground
    springs shifts the peak by less than 1/(2Q^2) relative, and a larger Q gives a higher,
    sharper peak."""
    f = np.linspace(40.0, 50.0, 20001)
    peaks = []
    for q in (20.0, 33.0, 60.0):
        c = dataclasses.replace(fig13, q=q)
        g = frequency_response(c, f).gain[0, 0]
        f_peak = f[np.argmax(g)]
        modes = eigenmodes(c).horizontal_frequencies_hz
        assert np.min(np.abs(modes - f_peak)) / f_peak < 1.0 / (2 * q**2) + 1e-3
        peaks.append(g.max())
    assert peaks[0] < peaks[1] < peaks[2]


def test_no_attenuation_gives_real_response_and_q_inf_accepted(fig13):
    c = dataclasses.replace(fig13, q=math.inf)
    h = frequency_response(c, [1.0, 10.0, 30.0]).values
    assert np.abs(h.imag).max() < 1e-12


def test_symmetric_tripod_has_no_cross_coupling():
    """Equal legs and feet, inertia symmetric about Z: X ground motion moves the platform
    along X only, and the X and Y responses are identical (three-fold symmetry)."""
    c = LVLConfig(total_inertia_kg_m2=ISOTROPIC)
    h = frequency_response(c, F[::10]).values
    assert np.abs(h[1, 0]).max() < 1e-9 * np.abs(h[0, 0]).max()
    assert np.allclose(h[0, 0], h[1, 1], rtol=1e-9)


def test_dynamic_compliance_is_reciprocal(fig14):
    """Maxwell-Betti: with the complex (but symmetric) stiffness the compliance
    (K_c - w^2 M)^-1 is symmetric, so point force -> point displacement is reciprocal."""
    m, k = mass_matrix(fig14), stiffness_matrix(fig14)
    a = k * (1 + 1j / fig14.q) - (2 * np.pi * 30.0) ** 2 * m
    g = np.linalg.inv(a)
    op = point_output_operator(
        fig14, [[0.05, 0.0, 0.02], [-0.03, 0.08, 0.0]], [[1, 0, 0], [0.3, 0.2, 1.0]]
    )
    transfer = op @ g @ op.T
    assert transfer[0, 1] == pytest.approx(transfer[1, 0], rel=1e-10)


@pytest.fixture
def fig14():
    return get_preset("fig14").config


def test_point_output_of_the_cog_equals_platform_output(fig13):
    op = point_output_operator(fig13, np.zeros((3, 3)), np.eye(3))
    a = frequency_response(fig13, F[::100], outputs=op).values
    b = frequency_response(fig13, F[::100]).values[:3]
    assert np.allclose(a, b, rtol=1e-12, atol=1e-14)


def test_names_and_errors(fig13):
    h = frequency_response(fig13, [1.0, 2.0])
    assert h.output_names == PLATFORM_OUTPUTS and h.values.shape == (6, 3, 2)
    assert h.get("platform x", "ground x").shape == (2,)
    with pytest.raises(ConfigError):
        h.get("sensor", "ground x")
    with pytest.raises(ConfigError):
        frequency_response(fig13, [-1.0])
    with pytest.raises(ConfigError):
        frequency_response(fig13, [1.0], inputs="wind")
    with pytest.raises(ConfigError):
        frequency_response(fig13, [1.0], method="fast")
    with pytest.raises(ConfigError):
        frequency_response(fig13, [1.0], outputs=np.ones((2, 5)))
    with pytest.raises(ConfigError):
        point_output_operator(fig13, [[0, 0, 0]], [[0, 0, 0]])


def test_every_link_rigid_gives_the_rigid_ground_motion():
    """With every link rigid no degree of freedom is left: the platform moves with the
    ground (identity for the translations, no rotation), at every frequency."""
    rigid = {k: math.inf for k in ("kv_p", "kh_p", "kv_g", "kh_g", "c_g")}
    tf = frequency_response(LVLConfig(**rigid), [0.0, 1.0, 45.0, 1e3])
    assert np.allclose(tf.values[:3], np.eye(3)[:, :, None] * np.ones(4), atol=1e-12)
    assert np.allclose(tf.values[3:], 0.0, atol=1e-12)


def test_select_by_names_or_indices(fig13):
    """select keeps the chosen outputs and inputs in the order asked, with their names."""
    h = frequency_response(fig13, F[::500], inputs="feet")
    s = h.select(["platform y", 0], "foot2 x")
    assert s.output_names == ("platform y", "platform x") and s.input_names == ("foot2 x",)
    assert s.values.shape == (2, 1, h.freq_hz.size)
    assert np.array_equal(s.values[0, 0], h.get("platform y", "foot2 x"))
    assert np.array_equal(s.values[1, 0], h.get("platform x", "foot2 x"))
    assert np.array_equal(h.select().values, h.values)
    assert np.array_equal(h.select(outputs=range(3)).values, h.values[:3])
    assert h.select(inputs=-1).input_names == ("foot3 z",)
    assert h.select([], "foot1 x").values.shape == (0, 1, h.freq_hz.size)
    s.values[...] = 0  # a copy
    assert np.any(h.values != 0)
    with pytest.raises(ConfigError, match="output"):
        h.select("platform q")
    with pytest.raises(ConfigError, match="input"):
        h.select(inputs=9)
    with pytest.raises(ConfigError, match="input"):
        h.select(inputs=[1.5])


def test_transfer_function_result_protocol(fig13):
    import json

    import matplotlib.pyplot as plt

    from seislvl.model import Result

    h = frequency_response(fig13, np.linspace(40.0, 50.0, 201))
    assert isinstance(h, Result)
    small = h.select(["platform x"], ["ground x"])
    assert json.loads(json.dumps(small.to_dict())) == small.to_dict()
    text = str(h)
    assert text.splitlines()[0] == (
        "transfer function: 6 outputs x 3 inputs, 201 frequencies 40-50 Hz"
    )
    assert len(text.splitlines()) == 1 + 18
    peak = next(line for line in text.splitlines() if "platform x / ground x" in line)
    k = int(np.argmax(h.gain[0, 0]))
    assert f"at {h.freq_hz[k]:9.3f} Hz" in peak
    ax = h.plot().ax
    labels = [line.get_label() for line in ax.get_lines()]
    assert labels == [f"model platform {c} / ground {c}" for c in "xyz"]
    plt.close(ax.figure)
    ax = h.select("platform rz").plot().ax  # no matching component: every pair
    assert len(ax.get_lines()) == 3
    plt.close(ax.figure)
