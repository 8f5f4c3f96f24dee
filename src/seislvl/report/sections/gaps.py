"""Why a published fit misses its Table 1 pair, in words (:func:`seislvl.model.fit_gap`'s
numbers, computed once per report run)."""

from __future__ import annotations

from seislvl.model import FitGap, fit_gap
from seislvl.report.results import Context, formula

__all__ = [
    "fig14_gap",
    "fit_gap_cause",
    "fit_gap_reason",
    "fit_gap_reference",
    "preset_gap",
]


def fig14_gap(ctx: Context) -> FitGap:
    """:func:`seislvl.model.fit_gap` of the Fig. 14 fit (computed once per run)."""
    return preset_gap(ctx, "fig14")


def preset_gap(ctx: Context, name: str) -> FitGap:
    """:func:`seislvl.model.fit_gap` of a fitted preset (fig13-fig15), once per run."""
    return ctx.shared(f"{name}_gap", lambda: fit_gap(name))


def fit_gap_cause(g: FitGap) -> str:
    """Why a published fit misses its Table 1 pair, in words, from :class:`FitGap`'s numbers."""
    kh = "/".join(f"{x:.3g}" for x in g.kh_g_n_m)
    cg = "/".join(f"{x:.3g}" for x in g.c_g_n_m_rad)
    low, high = g.measured_hz
    uneven = g.compliance_ratio > 1 + 1e-9
    best = (
        "the published assignment is the best"
        if g.best_ordering == "".join(str(k + 1) for k in range(len(g.kh_g_n_m)))
        else f"legs carrying the pairs of legs {g.best_ordering}"
    )
    legs = (
        f"The published {g.preset} fit (per-leg kh_g {kh} N/m, C_g {cg} N m/rad) makes leg "
        f"{g.softest_leg} the softest: its series compliance "
        f"{formula('1/kh_p + 1/kh_g + L^2/C_g')} is {g.compliance_ratio:.1f} times the "
        f"stiffest leg's, {100 * g.softest_ground_share:.0f} % of it in the ground. No "
        "assignment of the three published pairs to the legs lifts the lower mode above "
        f"{g.best_lower_hz:.1f} Hz ({best})."
        if uneven
        else f"The published {g.preset} fit gives the legs one kh_g = {g.kh_g_n_m[0]:.3g} N/m "
        f"and C_g = {g.c_g_n_m_rad[0]:.3g} N m/rad; "
        f"{100 * g.softest_ground_share:.0f} % of each leg's series compliance "
        f"{formula('1/kh_p + 1/kh_g + L^2/C_g')} is in the ground."
    )
    return (
        legs + f" Scaling all six values by "
        f"{g.scale_for_lower:.2f} brings the lower mode to {low:g} Hz and the upper one to "
        f"{g.upper_at_scale_hz:.1f} Hz (measured {high:g}): the published set is "
        + _verdict(g)
        + " for Eqs. 1-10 as printed; the preset is kept as published."
    )


def _verdict(g: FitGap) -> str:
    """'too soft overall and too uneven between the legs', or what of it applies."""
    uneven = g.compliance_ratio > 1 + 1e-9
    return (
        ("too soft" if g.scale_for_lower > 1 else "too stiff")
        + " overall"
        + (" and too uneven between the legs" if uneven else "")
    )


def fit_gap_reference(g: FitGap, where: str) -> str:
    """A short reference to :func:`fit_gap_cause`, given in full at ``where``: the verdict, the
    softest leg and the scale that fits the lower mode.

    Parameters
    ----------
    g : FitGap
        The fit's numbers.
    where : str
        Where the cause is given in full (a section title and the quantity).

    Returns
    -------
    str
        One sentence.
    """
    softest = f" (leg {g.softest_leg} the softest)" if g.compliance_ratio > 1 + 1e-9 else ""
    return (
        f"The published {g.preset} set is {_verdict(g)}{softest}: scaled by "
        f"{g.scale_for_lower:.2f} it puts the lower mode at {g.measured_hz[0]:g} Hz (the cause "
        f"in full: {where})."
    )


def fit_gap_reason(ctx: Context, g: FitGap, where: str) -> str:
    """Why a published fit misses its Table 1 pair: in full (:func:`fit_gap_cause`) the first
    time a report run gives it, at ``where``; everywhere after, a short reference to there
    (:func:`fit_gap_reference`), so that the same paragraph is not repeated.

    Parameters
    ----------
    ctx : Context
        The run (it remembers, per preset, where the cause was first given).
    g : FitGap
        The fit's numbers.
    where : str
        Where this explanation goes: the section's title and the quantity, unique in the
        report.

    Returns
    -------
    str
        The cause, or the reference.
    """
    said: dict[str, str] = ctx.shared("fit_gap_causes_given", dict)
    first = said.setdefault(g.preset, where)
    return fit_gap_cause(g) if first == where else fit_gap_reference(g, first)
