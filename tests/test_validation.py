"""The validation ladder of Sect. 4.2 / Fig. 10 and its analytic limits (Eqs. 15-16)."""

import dataclasses
import math

import numpy as np
import pytest

from seislvl.model import scaled_mass, series_stiffness, validation_ladder, vertical_frequency_hz
from seislvl.model.validation import ladder_base
from seislvl.report.published import ladder_value


@pytest.fixture(scope="module")
def ladder():
    return {s.key: s for s in validation_ladder()}


@pytest.fixture(scope="module")
def massless_ladder():
    base = dataclasses.replace(ladder_base(), leg_masses_kg=(1e-7,) * 3)
    return {s.key: s for s in validation_ladder(base=base)}


def test_analytic_steps_match_the_papers_printed_values(ladder):
    """Eq. 16: 3 x 1e6 N/m under 5.3 kg is the paper's 119.7 Hz; with kv_p = 3.3e6 N/m in
    series its 104.9 Hz (Sect. 4.2; both printed to 0.1 Hz, the tolerance of
    ``seislvl.report.published.ladder_value``)."""
    assert ladder_value(ladder["b"]).agrees(vertical_frequency_hz(1e6, 5.3))
    series = series_stiffness(3.3e6, 1e6)
    assert ladder_value(ladder["c"]).agrees(vertical_frequency_hz(series, 5.3))


def test_step_a_two_zero_horizontal_modes(ladder):
    """(a) Everything rigid but kh_g = 0: only the platform's horizontal translation is free.
    Rigid links are eliminated, so there is no spurious finite mode (the paper's large-number
    stiffness left one below 5e5 Hz)."""
    a = ladder["a"]
    assert len(a.modes) == 2
    assert np.all(a.modes.frequencies_hz == 0.0)
    assert set(a.modes.labels) == {"platform horizontal translation, degenerate pair"}
    assert a.modes.degenerate.all() and np.isnan(a.modes.direction_deg).all()


def test_step_b_vertical_mode_at_119p7_hz(ladder):
    """(b) kv_g = 1e6 N/m: with legs rigidly joined to the platform the whole 5.3 kg moves on
    three springs, exactly Eq. 16, whatever the leg masses."""
    b = ladder["b"]
    assert b.n_zero_modes == 2
    assert ladder_value(b).agrees(b.vertical_mode_hz)
    assert b.vertical_mode_hz == pytest.approx(b.analytic_hz, rel=1e-12)


def test_step_c_two_springs_in_series_104p9_hz(ladder, massless_ladder):
    """(c) kv_p released: 104.9 Hz for massless legs.  With the 75 g legs of the length law
    the platform mode is 105.8 Hz (the legs' mass sits between the two springs)."""
    assert ladder_value(massless_ladder["c"]).agrees(massless_ladder["c"].vertical_mode_hz)
    c = ladder["c"]
    # the total stays 5.3 kg: the legs' share of it sits between the two springs and moves
    # less than the platform, so the mode rises above Eq. 16's, by more than the printed 0.1 Hz
    assert c.vertical_mode_hz > massless_ladder["c"].vertical_mode_hz
    assert not ladder_value(c).agrees(c.vertical_mode_hz)
    # the three feet's vertical modes appear, far above
    assert len(c.modes) == 6
    feet = [
        f
        for f, lab in zip(c.modes.frequencies_hz, c.modes.labels, strict=True)
        if lab.endswith("vertical")
    ]
    assert len(feet) == 3 and min(feet) > 1000.0


def test_step_d_leg_horizontal_modes_come_down(ladder):
    """(d) kh_p = 7.9e5 N/m: 12 DOF, the feet's horizontal modes appear, two zero modes
    remain because kh_g is still zero."""
    d = ladder["d"]
    assert len(d.modes) == 12
    assert d.n_zero_modes == 2
    horizontal = [lab for lab in d.modes.labels if lab.endswith("horizontal")]
    assert len(horizontal) == 6


def test_step_e_no_zero_mode_left(ladder):
    """(e) kh_g = 1e5 N/m: the structure is embedded, the zero modes disappear.  The lowest
    pair follows kh_p and kh_g in series under the whole mass (within the legs' share)."""
    e = ladder["e"]
    assert e.n_zero_modes == 0 and e.expected_zero_modes == 0
    expected = vertical_frequency_hz(series_stiffness(7.9e5, 1e5), 5.3)
    assert e.modes.frequencies_hz[:2] == pytest.approx([expected] * 2, rel=0.02)


def test_step_f_rotations_added(ladder):
    """(f) 21 DOF: the translation modes reappear, mixed with rotations; rocking and yaw
    appear.  The vertical platform mode is unchanged (it does not couple to rotation for a
    symmetric tripod, up to the inertia's small off-diagonal terms)."""
    f = ladder["f"]
    assert len(f.modes) == 21 and f.n_zero_modes == 0
    labels = set(f.modes.labels)
    assert "platform yaw" in labels
    assert sum(label.startswith("platform rocking") for label in f.modes.labels) == 2
    assert f.vertical_mode_hz == pytest.approx(ladder["e"].vertical_mode_hz, rel=1e-3)
    # rotations only add flexibility to the horizontal modes (Rayleigh: more DOF, lower f)
    assert f.modes.horizontal_frequencies_hz.max() < ladder["e"].modes.frequencies_hz[1]


def test_scaled_mass_scales_inertia():
    base = ladder_base()
    assert base.total_mass_kg == 5.3
    assert base.total_inertia_kg_m2[0][0] == pytest.approx(0.237 * 5.3 / 9.082)
    back = scaled_mass(base, 9.082)
    assert back.total_inertia_kg_m2[2][2] == pytest.approx(0.108)


def test_series_stiffness():
    assert series_stiffness(2.0, 2.0) == 1.0
    assert math.isclose(series_stiffness(3.3e6, 1e6), 3.3e6 / 4.3)


def test_steps_follow_the_result_protocol(ladder):
    import json

    import matplotlib.pyplot as plt

    from seislvl.model import Result

    b = ladder["b"]
    assert isinstance(b, Result)
    d = b.to_dict()
    assert json.loads(json.dumps(d)) == d
    assert d["key"] == "b" and d["paper_hz"] == 119.7 and d["n_zero_modes"] == 2
    assert d["vertical_mode_hz"] == pytest.approx(b.vertical_mode_hz)
    text = str(b)
    assert text.startswith("(b) kv_g = 1e6 N/m released: 3 modes, 2 at 0 Hz (expected 2)")
    assert "Eq. 16 119.74 Hz" in text and "paper 119.7 Hz" in text
    assert "vertical mode" not in str(ladder["a"])  # no platform vertical mode in step a
    ax = ladder["f"].plot().ax
    assert ax.get_title().startswith("(f) rotations added") and len(ax.get_lines()) == 21
    plt.close(ax.figure)
