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


def test_the_cause_of_a_missed_fit_is_given_once_per_run_then_referred_to():
    """The ~90-word cause of the fig14 miss was repeated in full at every difference (six
    times in the quick report): the first place gives it, the others refer to there."""
    from seislvl.report.sections import fit_gap_reason

    ctx = Context(Settings.for_mode(True))
    g = fig14_gap(ctx)
    first = fit_gap_reason(ctx, g, "'Table 1', row 5 (fig14), lower resonance")
    assert first == fit_gap_cause(g)
    again = fit_gap_reason(ctx, g, "'Figs. 13-15', fig14 peak of platform x / ground x")
    assert "the cause in full: 'Table 1', row 5 (fig14), lower resonance" in again
    assert f"{g.scale_for_lower:.2f}" in again and f"leg {g.softest_leg}" in again
    assert len(again.split()) < len(first.split()) / 2
    assert fit_gap_reason(ctx, g, "'Table 1', row 5 (fig14), lower resonance") == first
    assert fit_gap_reason(Context(Settings.for_mode(True)), g, "elsewhere") == first  # new run


def test_no_explanation_is_repeated_in_a_report(tmp_path):
    """The sections that explain the fig14 miss, built as one run: the cause appears once."""
    from seislvl.report import reproduce

    rep = reproduce(
        tmp_path / "r", quick=True, sections=["table1", "assumptions", "transfer"],
        figure_workers=0,
    )  # fmt: skip
    texts = [c.explanation for s in rep.section_results for c in [*s.comparisons, *s.checks]]
    cause = fit_gap_cause(fig14_gap(Context(Settings.for_mode(True))))
    assert sum(cause in t for t in texts) == 1
    assert sum("the cause in full" in t for t in texts) >= 4


def test_the_accepted_kv_g_range_is_filled():
    """The "accepted kv_g" column read a key the run's summary never holds (it gives the kh_g
    and C_g ranges only), so it was always "-": it is read from the accepted draws."""
    import numpy as np

    from seislvl.ground import MonteCarloResult
    from seislvl.report.sections.ground import accepted_range

    kv = np.array([2e5, 3e6, 7e7, 9e7])
    run = MonteCarloResult(
        data_hz=(40.0, 41.0), sigma_hz=0.1, n_draws=4, seed=0, per_foot=False,
        kh_g=np.array([1e5, 2e5, 3e5, 4e5]), c_g=np.array([1e3, 2e3, 3e3, 4e3]), kv_g=kv,
        horizontal_frequencies_hz=np.zeros((4, 2)), chi2=np.array([0.1, 0.5, 1.0, 50.0]),
        chi2_min=0.1, best={}, ambiguous=np.zeros(4, dtype=bool),
    )  # fmt: skip
    assert accepted_range(run, "kv_g") == "2e+05-7e+07"  # the fourth draw is not accepted
    assert accepted_range(run, "kh_g") == "1e+05-3e+05"
    none = dataclasses.replace(run, chi2_min=-10.0)
    assert accepted_range(none, "kv_g") == "-"
