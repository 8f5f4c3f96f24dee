"""Section helpers: the Fig. 14 difference in words, from the library's numbers
(seislvl.report.sections).  The physics they assemble is tested with the library: test_fit_gap,
test_singular, test_peaks, test_split_half, test_bootstrap."""

import dataclasses

from seislvl.model import fit_gap
from seislvl.report import Context, Settings
from seislvl.report.sections import fig14_gap, fit_gap_cause


def test_fig14_cause_is_written_from_the_gap():
    ctx = Context(Settings.for_mode(True))
    g = fig14_gap(ctx)
    assert g is fig14_gap(ctx)  # computed once per run
    assert g == fit_gap("fig14")
    text = fit_gap_cause(g)
    assert f"leg {g.softest_leg}" in text and f"{g.best_lower_hz:.1f} Hz" in text
    assert f"{g.scale_for_lower:.2f}" in text and f"{g.upper_at_scale_hz:.1f} Hz" in text
    other = dataclasses.replace(
        g,
        leg_compliance_m_n=g.leg_compliance_m_n[::-1],
        ground_compliance_m_n=g.ground_compliance_m_n[::-1],
        scale_for_lower=2.5,
        best_ordering="321",
    )
    changed = fit_gap_cause(other)
    assert "leg 1" in changed and "2.50" in changed and "legs 321" in changed
