"""Eigenmodes: orthogonality, scaling laws, symmetry, labels, and the paper's lab fits."""

import dataclasses
import math

import numpy as np
import pytest

from seislvl.model import (
    PRESETS,
    LVLConfig,
    eigenmodes,
    get_preset,
    mass_matrix,
    mode_count_range,
    stiffness_matrix,
    sweep,
)
from seislvl.report.published import table1_value

ISOTROPIC = ((0.24, 0.0, 0.0), (0.0, 0.24, 0.0), (0.0, 0.0, 0.108))


def test_shapes_are_mass_normalised(fig13):
    modes = eigenmodes(fig13)
    m, k = mass_matrix(fig13), stiffness_matrix(fig13)
    phi = modes.shapes
    assert np.allclose(phi.T @ m @ phi, np.eye(21), atol=1e-10)
    omega2 = (2 * np.pi * modes.frequencies_hz) ** 2
    assert np.allclose(phi.T @ k @ phi, np.diag(omega2), rtol=1e-9, atol=1e-6 * omega2.max())
    assert np.allclose(modes.energy.sum(axis=0), 1.0)
    assert np.all(np.diff(modes.frequencies_hz) >= 0)


def _explicit(c):
    return dataclasses.replace(c, kh_p=c.effective_kh_p, leg_masses_kg=c.effective_leg_masses_kg)


def test_stiffness_times_four_doubles_frequencies(fig13):
    c = _explicit(fig13)
    f = eigenmodes(c).frequencies_hz
    scaled = dataclasses.replace(
        c,
        **{k: tuple(4 * x for x in getattr(c, k)) for k in ("kv_p", "kh_p", "kv_g", "kh_g", "c_g")},
    )
    assert np.allclose(eigenmodes(scaled).frequencies_hz, 2 * f, rtol=1e-9)


def test_masses_times_four_halve_frequencies(fig13):
    c = _explicit(fig13)
    f = eigenmodes(c).frequencies_hz
    scaled = dataclasses.replace(
        c,
        total_mass_kg=4 * c.total_mass_kg,
        total_inertia_kg_m2=tuple(tuple(4 * x for x in row) for row in c.total_inertia_kg_m2),
        leg_masses_kg=tuple(4 * m for m in c.leg_masses_kg),
    )
    assert np.allclose(eigenmodes(scaled).frequencies_hz, f / 2, rtol=1e-9)


def test_no_ground_gives_exactly_six_rigid_body_modes():
    """Without ground the assembly is free: six rigid-body modes, provided the leg-platform
    joint resists relative tilt (kr_p > 0, the legs being screwed at two places)."""
    modes = eigenmodes(LVLConfig(kv_g=0.0, kh_g=0.0, c_g=0.0, kr_p=1e3))
    assert np.count_nonzero(modes.frequencies_hz == 0.0) == 6
    assert modes.frequencies_hz[6] > 100.0
    translation_only = eigenmodes(LVLConfig(kv_g=0.0, kh_g=0.0, c_g=0.0), rotations=False)
    assert np.count_nonzero(translation_only.frequencies_hz == 0.0) == 3


def test_no_ground_in_the_papers_joint_adds_six_leg_swing_mechanisms():
    """In Eqs. 7-9 as written a leg hangs from one point spring, which transmits no moment:
    with no ground each leg swings freely about its top in two directions, so the free
    assembly has 6 rigid-body modes plus 6 zero-frequency leg mechanisms."""
    modes = eigenmodes(LVLConfig(kv_g=0.0, kh_g=0.0, c_g=0.0))
    zero = modes.frequencies_hz == 0.0
    assert np.count_nonzero(zero) == 12
    legs = [modes.labels[k] for k in np.flatnonzero(zero) if modes.labels[k].startswith("leg")]
    assert len(legs) >= 3


def test_symmetric_tripod_gives_degenerate_horizontal_pair():
    """Equal legs, equal feet and an inertia symmetric about Z: the three-fold symmetry makes
    the two horizontal modes degenerate (to round-off).  The pair is named and flagged
    degenerate; its directions are undefined, and the labels say so instead of naming the
    convention's X and Y."""
    modes = eigenmodes(LVLConfig(total_inertia_kg_m2=ISOTROPIC))
    f = modes.horizontal_frequencies_hz
    assert f[1] - f[0] < 1e-12 * f[0]
    pair = modes.horizontal_resonances()
    i, j = pair
    assert pair.degenerate and not pair.ambiguous
    assert "directions are undefined" in pair.reason
    for k in (i, j):
        assert modes.labels[k] == "platform horizontal translation, degenerate pair"
        assert np.isnan(modes.direction_deg[k]) and modes.degenerate[k]
    assert modes.to_dict()["horizontal_direction_deg"][i] is None


def test_table2_inertia_keeps_pair_nearly_degenerate(fig13):
    """With Table 2's (slightly anisotropic) inertia the pair stays within 0.5 %."""
    f = eigenmodes(fig13).horizontal_frequencies_hz
    assert f[1] / f[0] - 1 < 5e-3


def test_series_law_of_leg_and_ground_compliances(series_tripod):
    """With rigid vertical links, no CoG offset and (near) massless legs, each leg is three
    compliances in series: 1/k = 1/kh_p + 1/kh_g + L^2/C_g (leg rotating on the ground torque).
    This is the origin of the trade-off curve of Eq. 19."""
    from conftest import SERIES

    c = series_tripod
    L, kh_p, kh_g, c_g = (SERIES[k] for k in ("length", "kh_p", "kh_g", "c_g"))
    k_leg = 1 / (1 / kh_p + 1 / kh_g + L**2 / c_g)
    expected = math.sqrt(3 * k_leg / c.total_mass_kg) / (2 * math.pi)
    assert eigenmodes(c).horizontal_frequencies_hz == pytest.approx([expected] * 2, rel=1e-4)
    modes = eigenmodes(c)
    yaw = modes.frequencies_hz[modes.labels.index("platform yaw")]
    from seislvl.model import lvl_bodies

    j_zz = lvl_bodies(c).platform_inertia_kg_m2[2, 2]
    assert yaw == pytest.approx(math.sqrt(3 * k_leg * 0.125**2 / j_zz) / (2 * math.pi), rel=1e-4)


def test_horizontal_pair_is_tracked_by_energy_not_rank():
    """On soft vertical ground the rocking modes drop below the horizontal ones; the pair must
    still be the platform's horizontal translations."""
    modes = eigenmodes(LVLConfig(kv_g=1e5))
    i, j = modes.horizontal_pair()
    assert (i, j) != (0, 1)
    assert all(
        "translation" in modes.labels[k] and "translation Z" not in modes.labels[k] for k in (i, j)
    )
    assert modes.platform_horizontal_share[[i, j]].min() > 0.5


def test_to_dict_is_json_ready(fig13):
    import json

    d = eigenmodes(fig13).to_dict()
    assert len(d["frequencies_hz"]) == len(d["labels"]) == 21
    json.dumps(d, allow_nan=False)


def _against_table1(name):
    """The preset's pair and Table 1's published values of its row, both sorted low/high, as
    the report compares them (``seislvl.report.published.table1_value``: the printed value
    with the 0.3 Hz measurement uncertainty of Sect. 3.4)."""
    preset = get_preset(name)
    row = preset.measured
    cols = sorted(("fx_hz", "fy_hz"), key=lambda c: getattr(row, c))
    paper = [table1_value(row.number, c) for c in cols]
    return paper, eigenmodes(preset.config).horizontal_frequencies_hz


def test_fig13_published_fit_against_table1_row1():
    """Fig. 13 fit (Q = 33, kh_g = 3.15e5 N/m, C_g = 3.7e4 N m/rad) against the measured
    45.4/45.4 Hz of Table 1 row 1: the model's 45.17/45.19 Hz (0.5 % low) agree within the
    paper's 0.3 Hz measurement uncertainty (Sect. 3.4), with the two quantities the paper
    does not give at their defaults (CoG in the attachment plane, kv_g = 1e6 N/m); a CoG 3 cm
    above the plane would give 48.4/49.6 Hz at this kv_g (veering with rocking) and 44.76 Hz
    at 1e7 N/m."""
    paper, f = _against_table1("fig13")
    assert [p.value for p in paper] == [45.4, 45.4]
    assert all(p.agrees(float(x)) for p, x in zip(paper, f, strict=True))


def test_fig15_published_fit_against_table1_row6():
    """Fig. 15 fit (Q = 40, kh_g = 2.9e5 N/m, C_g = 1.72e4 N m/rad) against 40.1/40.2 Hz
    (Table 1 row 6, measured on the SP axes): the model's 40.21/40.21 Hz agree within the
    0.3 Hz measurement uncertainty (Sect. 3.4)."""
    paper, f = _against_table1("fig15")
    assert [p.value for p in paper] == [40.1, 40.2]
    assert all(p.agrees(float(x)) for p, x in zip(paper, f, strict=True))


def test_fig14_published_fit_disagrees_with_table1_row5():
    """Fig. 14's per-leg fit against 36.1/37.6 Hz (Table 1 row 5): the model gives
    28.0/34.0 Hz (-22 % / -10 %) with kv_g = 5.5e5 N/m (sand, Fig. 20), the same on rigid
    vertical ground (the CoG in the attachment plane leaves kv_g without effect), and
    27.3/30.9 Hz with the CoG 3 cm higher.  No ordering of the published per-leg values
    onto the legs lifts the lower mode above 28 Hz: leg 3's kh_g = 0.63e5 N/m makes that leg's
    series compliance (1/kh_p + 1/kh_g + L^2/C_g) dominate, and the total horizontal
    stiffness is about 20 % below what 36-38 Hz needs.  We think the paper's model or its
    printed per-leg values differ from Eqs. 1-10 as written (e.g. the leg numbering used for
    the fit); the preset is kept as published and the gap is reported, not tuned away."""
    import itertools

    c = get_preset("fig14").config
    paper, f = _against_table1("fig14")
    assert [p.value for p in paper] == [36.1, 37.6]
    assert not any(p.agrees(float(x)) for p, x in zip(paper, f, strict=True))
    assert 27.0 < f[0] < 29.0 and 33.0 < f[1] < 35.0
    best_low = max(
        eigenmodes(
            dataclasses.replace(
                c, kh_g=tuple(c.kh_g[i] for i in p), c_g=tuple(c.c_g[i] for i in p), kv_g=math.inf
            )
        ).horizontal_frequencies_hz[0]
        for p in itertools.permutations(range(3))
    )
    assert best_low < 30.0 and not paper[0].agrees(best_low)


def test_only_two_modes_below_50hz_needs_stiff_vertical_ground():
    """Sect. 5.1: "only two of the obtained frequencies are below 50 Hz".  For the Fig. 13 fit
    this holds in the model for kv_g above about 1.57e6 N/m; below, the two rocking modes
    fall under 50 Hz too.  At the paper's kv_g = 1e6 N/m (Fig. 10, Fig. 12 caption, the
    preset's value) they lie at 42.5 and 44.7 Hz, so the statement does not hold there: a
    difference from the paper, reported in the README."""
    c = get_preset("fig13").config
    modes = eigenmodes(c)
    assert modes.count_below(50.0) == 4
    assert {modes.labels[0][:17], modes.labels[1][:17]} == {"platform rocking,"}
    r = mode_count_range(c, "kv_g")
    assert 1.0e6 < r.lower < 2.0e6
    assert r.upper == pytest.approx(1e12)
    assert eigenmodes(dataclasses.replace(c, kv_g=0.9 * r.lower)).count_below(50.0) > 2
    assert eigenmodes(dataclasses.replace(c, kv_g=1.1 * r.lower)).count_below(50.0) == 2


def test_fig15_yaw_mode_is_below_50hz():
    """For the Fig. 15 fit the yaw mode (46 Hz) lies below 50 Hz for every kv_g: the model
    cannot satisfy 'only two modes below 50 Hz' there (5 modes at the preset's 1e6 N/m, where
    the rocking modes are below 50 Hz too; 3 at 1e7 N/m)."""
    c = get_preset("fig15").config
    assert eigenmodes(c).count_below(50.0) == 5
    modes = eigenmodes(dataclasses.replace(c, kv_g=1e7))
    assert modes.count_below(50.0) == 3
    assert modes.labels[2] == "platform yaw"
    assert mode_count_range(c, "kv_g", n=21).lower is None


def test_kv_g_leaves_the_pair_alone_with_the_cog_in_the_attachment_plane():
    """Sect. 5.1: "if k_v^g increases by six orders of magnitude, neither of the horizontal
    resonance frequencies are impacted".  With the default CoG height (0, in the attachment
    plane) the Fig. 13 pair moves by < 0.1 % over kv_g = 1e5-1e11 N/m; with the CoG 1 cm
    above the plane by 2-3 %, 3 cm by 9-12 % (translation couples to rocking, whose frequency
    kv_g sets): the evidence for the default of ``cg_height_m``."""
    c = get_preset("fig13").config
    assert c.cg_height_m == 0.0
    grid = np.geomspace(1e5, 1e11, 13)
    spread = {}
    for h in (0.0, 0.01, 0.03):
        f = sweep(dataclasses.replace(c, cg_height_m=h), "kv_g", grid).horizontal_frequencies_hz
        spread[h] = np.ptp(f, axis=0).max() / f.min()
    assert spread[0.0] < 1e-3
    assert 0.01 < spread[0.01] < 0.05
    assert spread[0.03] > 0.08


def test_higher_centre_of_gravity_lowers_horizontal_modes():
    """The CoG height (not in the paper) couples translation to rocking.  With the rocking
    modes above the pair (kv_g = 1e7 N/m: 77/81 Hz), a higher CoG lowers the horizontal
    frequencies (45.16 Hz at 0, 44.76 at 3 cm, 41.55 at 10 cm), with no branch switch.  With
    the rocking modes below (the preset's kv_g = 1e6 N/m) it pushes the pair up until the two
    branches veer, and the sweep flags the switches instead of joining two branches; from
    1 cm on four modes share the horizontal motion and the pair is flagged ambiguous."""
    c = get_preset("fig13").config
    s = sweep(dataclasses.replace(c, kv_g=1e7), "cg-height", np.linspace(0.0, 0.1, 11))
    assert np.all(np.diff(s.horizontal_frequencies_hz[:, 0]) < 0) and not s.branch_switch.any()
    soft = sweep(c, "cg-height", np.linspace(0.0, 0.1, 11))
    # one mode of the pair passes to the lower branch between 1 and 2 cm, the other between
    # 5 and 6 cm; each step replaces one mode (a mean MAC of 0.5 would not flag it)
    assert np.flatnonzero(soft.branch_switch).tolist() == [1, 5]
    assert np.all(soft.continuity[[1, 5]] < 0.01)
    assert np.all(np.diff(soft.horizontal_frequencies_hz[:2, 0]) > 0)
    assert soft.ambiguous[1:].all()


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_every_preset_solves(name):
    modes = eigenmodes(PRESETS[name].config)
    assert len(modes) == 21
    assert np.all(modes.frequencies_hz > 0)
    f = modes.horizontal_frequencies_hz
    assert 20.0 < f[0] <= f[1] < 60.0


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_pair_is_where_a_horizontal_sensor_sees_the_peaks(name):
    """Every preset's pair matches the peaks of the platform's horizontal transfer function
    (rigid ground motion along each mode's azimuth -> platform translation along it, Eq. 14
    with the preset's Q) within 0.1 Hz.  Along its own azimuth a mode is resolved from its
    partner (which moves perpendicular to it) even when the two are nearly degenerate."""
    from seislvl.frequency import frequency_response

    config = PRESETS[name].config
    modes = eigenmodes(config)
    pair = modes.horizontal_pair()
    f = np.arange(15.0, 70.0, 0.005)
    h = frequency_response(config, f).values[:2, :2]  # platform x, y <- ground x, y
    for k in pair:
        az = np.radians(modes.direction_deg[k])
        n = np.array([np.cos(az), np.sin(az)])
        gain = np.abs(np.einsum("i,ijf,j->f", n, h, n))
        assert f[np.argmax(gain)] == pytest.approx(modes.frequencies_hz[k], abs=0.1), name


def test_to_dict_gives_each_modes_horizontal_share(fig13):
    """The JSON of `seislvl modes` carries what the rule decides on: the horizontal share
    of every mode, the pair's shares being the two the rule picked."""
    m = eigenmodes(fig13)
    d = m.to_dict()
    assert d["horizontal_share"] == pytest.approx(m.platform_horizontal_share.tolist())
    i, j = d["horizontal_pair"]
    assert min(d["horizontal_share"][i], d["horizontal_share"][j]) > 0.9


def test_result_protocol(fig13):
    """to_dict (the JSON), format_text (the command line's table, the pair marked) and plot."""
    import json

    import matplotlib.pyplot as plt

    from seislvl.model import Result

    modes = eigenmodes(fig13)
    assert isinstance(modes, Result)
    assert json.loads(json.dumps(modes.to_dict())) == modes.to_dict()
    text = str(modes)
    assert text == modes.format_text()
    rows = text.splitlines()
    pair_lines = modes.horizontal_resonances().format_text().splitlines()
    assert rows[0].split()[:3] == ["mode", "f", "[Hz]"]
    assert len(rows) == 21 + 2 + len(pair_lines) and rows[-len(pair_lines) :] == pair_lines
    marked = [k for k, row in enumerate(rows[1:22]) if row.endswith(" *")]
    assert marked == list(modes.horizontal_pair())
    ax = modes.plot().ax
    assert ax.get_ylabel() == "frequency [Hz]" and len(ax.get_lines()) == 21
    plt.close(ax.figure)


def test_degenerate_pair_is_turned_about_the_vertical_onto_x():
    """An exactly symmetric tripod: the degenerate translation pair's basis is a convention,
    turned (with seislvl.frames) so that its first mode moves along X only, and it stays
    M-orthonormal; the directions are reported undefined (NaN), not as the convention's
    0 and 90 degrees."""
    c = LVLConfig(total_inertia_kg_m2=ISOTROPIC)
    modes = eigenmodes(c)
    i, j = modes.horizontal_pair()
    h, _ = modes.horizontal_shares()
    assert h[1, i] == pytest.approx(0.0, abs=1e-14) and abs(h[0, i]) > 0.1
    assert np.isnan(modes.direction_deg[[i, j]]).all()
    m = mass_matrix(c)
    pair = modes.shapes[:, [i, j]]
    assert np.allclose(pair.T @ m @ pair, np.eye(2), atol=1e-12)
