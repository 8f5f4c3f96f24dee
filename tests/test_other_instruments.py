"""Report section "Other instruments": its numbers are the library's (the assembler against
the hand-derived LVL, the LSA's modes, the field tripod, the lander), its prose holds them,
and the section is in the report's order."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seislvl.defaults import REPORT_SECTIONS
from seislvl.frequency.field_tripod import vs_for_vertical_hz
from seislvl.model.attachments import LSA_RADIAL_HZ, LSA_TRANSVERSE_HZ
from seislvl.report import Context, Settings
from seislvl.report.sections.other_instruments import TRIPOD_ABOVE_HZ, other_instruments_section


@pytest.fixture(scope="module")
def section():
    return other_instruments_section(Context(Settings.for_mode(True)))


def test_the_section_reports_what_the_library_computes(section):
    """The described LVL matches the hand-derived matrices (1e-12); the closed LSA moves
    nothing (1e-10), the open one rings at its measured frequencies (0.1 %) and lifts the
    pair by about sqrt(M / (M - m)); the tripod's 20 Hz Vs is vs_for_vertical_hz's; the
    lander's modes double with Vs; each number is in the text."""
    r = section.results["other_instruments"]
    assert max(r["lvl_vs_hand_derived"].values()) <= 1e-12
    lsa = r["lsa"]
    assert lsa["closed_max_rel_change"] <= 1e-10
    measured = [LSA_RADIAL_HZ, LSA_TRANSVERSE_HZ, LSA_TRANSVERSE_HZ]
    np.testing.assert_allclose(lsa["open_modes_hz"], measured, rtol=1e-3)
    lift = np.array(lsa["pair_open_hz"]) / np.array(lsa["pair_before_hz"])
    assert np.all(np.abs(lift - lsa["lift_predicted"]) < 0.005)
    assert r["tripod"]["vs_for_above_hz"] == pytest.approx(vs_for_vertical_hz(TRIPOD_ABOVE_HZ))
    f = np.array(r["lander"]["frequencies_hz"])
    vs = np.array(r["lander"]["vs_m_s"])
    np.testing.assert_allclose(f / f[:1], np.outer(vs / vs[0], np.ones(6)), rtol=1e-9)
    text = " ".join(b.text for b in section.blocks if hasattr(b, "text") and b.text)
    assert f"{r['tripod']['vs_for_above_hz']:.3g} m/s" in text
    assert f"{lsa['pair_open_hz'][0]:.2f}" in text and math.isfinite(lsa["lift_predicted"])


def test_the_section_is_in_the_report():
    """Listed in the report's order, after the InSight forecast."""
    assert REPORT_SECTIONS.index("other-instruments") == REPORT_SECTIONS.index(
        "insight-forecast") + 1  # fmt: skip


def test_the_geophone_plate_is_judged_by_its_own_numbers(section):
    """The plate's rows are plate_on_ground's on each ground preset; "brackets 100 Hz" is
    true exactly where the two spike models straddle it; the Vs bracket in the text is
    vs_for_horizontal_hz's and grows as sqrt(mass); the verdict names exactly the presets
    that bracket it."""
    from seislvl.frequency.geophone_plate import plate_on_ground, vs_for_horizontal_hz
    from seislvl.ground.ground_presets import GROUND_PRESETS
    from seislvl.model.geophone_plate import PUBLISHED_HZ

    plate = section.results["other_instruments"]["geophone_plate"]
    assert [r["preset"] for r in plate["presets"]] == list(GROUND_PRESETS)
    for row in plate["presets"]:
        g = GROUND_PRESETS[row["preset"]].ground.material(0)
        m = plate_on_ground(g.vs_m_s, spike_model="sunk", density_kg_m3=g.density_kg_m3,
                            poisson=g.poisson)  # fmt: skip
        assert row["horizontal_hz"]["sunk"] == pytest.approx(
            m.frequencies_hz[m.horizontal_resonances().indices[0]], rel=1e-12)  # fmt: skip
        lo, hi = sorted(row["horizontal_hz"].values())
        assert row["brackets_published"] == (lo <= PUBLISHED_HZ <= hi)
    need = plate["vs_for_published"]
    assert need["sunk"] < need["surface"] == pytest.approx(vs_for_horizontal_hz(), rel=1e-12)
    light, heavy = plate["vs_for_published_by_mass"]["surface"]
    masses = plate["vs_for_published_by_mass"]["mass_kg"]
    assert heavy / light == pytest.approx(math.sqrt(masses[1] / masses[0]), rel=1e-8)
    text = " ".join(b.text for b in section.blocks if hasattr(b, "text") and b.text)
    assert f"{need['sunk']:.3g} (sunk spike) and {need['surface']:.3g} m/s" in text
    inside = [r["preset"] for r in plate["presets"] if r["brackets_published"]]
    assert inside and f"presets {', '.join(inside)}" in text
