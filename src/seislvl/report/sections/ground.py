"""Report sections on the ground: the Poulos & Davis numbers of Sect. 5.1.1 and the Monte Carlo
inversions of Table 1 (Sect. 5.1.2, Eqs. 18-19, Fig. 21).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from seislvl.ground import (
    MonteCarloResult,
    Priors,
    chi2,
    horizontal_frequencies,
    monte_carlo,
    plate_stiffness,
    split_half,
    stiffness_ratio,
    youngs_modulus_from_p_modulus_relation,
    youngs_modulus_from_vs,
)
from seislvl.model import PRESETS, TABLE1, get_preset, kv_g_for_surface
from seislvl.report.figures import trade_off_figure
from seislvl.report.published import RESONANCE_SIGMA, as_printed, paper_value, statement
from seislvl.report.results import Context, SectionResult, formula

__all__ = [
    "FIG21_ROW",
    "KV_G_FREE_N_M",
    "accepted_range",
    "ground_section",
    "inversion_section",
]

#: Prior range of kv_g when it is drawn too [N/m].
KV_G_FREE_N_M = (1e5, 1e8)
#: The Table 1 row whose kv_g-free run is drawn as the Fig. 21 analogue (CNES sand).
FIG21_ROW = 3

#: Young's modulus from rho V^2 taken as the P-wave modulus, and from the shear-wave speed.
_P_RELATION = formula("rho V^2 (1+nu)(1-2nu)/(1-nu)")
_S_RELATION = formula("2 rho Vs^2 (1+nu)")


def _ratio_cause(printed: float, radius_m: float, nu: float) -> str:
    """What Eq. 17 needs to give the printed kh_g / C_g: the radius at the printed nu, or the
    nu at the printed radius (the ratio falls as 1/a^2 and as nu grows)."""
    from scipy.optimize import brentq

    ratio = float(stiffness_ratio(nu, radius_m=radius_m))
    radius_needed = radius_m * np.sqrt(ratio / printed)
    lo, hi = -0.99, 0.499
    f = lambda v: float(stiffness_ratio(v, radius_m=radius_m)) - printed  # noqa: E731
    nu_text = (
        f"nu = {brentq(f, lo, hi, xtol=1e-12):.4f}"
        if f(lo) * f(hi) < 0
        else f"no nu in ({lo:g}, {hi:g})"
    )
    return (
        f"Eq. 17 gives the printed {printed:g} rad/m^2 with a = {100 * radius_needed:.4g} cm at "
        f"nu = {nu:g}, or with {nu_text} at a = {100 * radius_m:g} cm."
    )


def ground_section(ctx: Context) -> SectionResult:
    """Sect. 5.1.1: Eq. 17 with the paper's density, wave speed, Poisson ratio and radius."""
    sec = SectionResult("ground", "Sect. 5.1.1: Poulos & Davis (Eq. 17)")
    rho = np.array(paper_value("poulos_davis.density").value)
    speed = np.array(paper_value("poulos_davis.speed").value)
    nu = float(paper_value("poulos_davis.nu").value)  # type: ignore[arg-type]
    a = float(paper_value("poulos_davis.radius").value) / 100.0  # type: ignore[arg-type]
    e = youngs_modulus_from_p_modulus_relation(rho, speed, nu)
    e_s = youngs_modulus_from_vs(rho, speed, nu)
    p = plate_stiffness(e, nu, radius_m=a)
    ratio = float(stiffness_ratio(nu, radius_m=a))
    sec.results["poulos_davis"] = {
        "ratio": ratio,
        "E_pa": e,
        "E_from_vs_pa": e_s,
        "kh_g_n_m": p.kh_n_m,
        "c_g_n_m_rad": p.c_n_m_rad,
    }
    pv_ratio = paper_value("poulos_davis.ratio")
    pv_e = paper_value("poulos_davis.youngs_modulus")
    pv_kh, pv_c = paper_value("poulos_davis.kh_g"), paper_value("poulos_davis.c_g")
    e_hi = float(pv_e.value[1]) * 1e6  # type: ignore[index]
    c_from_printed = float(plate_stiffness(e_hi, nu, radius_m=a).c_n_m_rad)
    sec.compare("kh_g / C_g", pv_ratio, ratio, lambda: _ratio_cause(float(pv_ratio.value), a, nu))
    e_paper = np.array(pv_e.value) * 1e6
    sec.compare(
        f"E from {_P_RELATION}, V taken as the P-wave modulus' speed",
        pv_e,
        (e[0] / 1e6, e[1] / 1e6),
        lambda: (  # E grows as V^2: the speeds that would give the printed ends
            f"The printed {pv_e.printed} MPa would need V = "
            f"{speed[0] * np.sqrt(e_paper[0] / e[0]):.4g}-"
            f"{speed[1] * np.sqrt(e_paper[1] / e[1]):.4g} m/s at the printed densities."
        ),
    )
    factor = float(e_s[0] / e[0])
    sec.compare(
        f"E from {_S_RELATION}, V taken as the shear-wave speed the paper names",
        pv_e,
        (e_s[0] / 1e6, e_s[1] / 1e6),
        lambda: (
            "The paper calls V 'a shear wave velocity', but its E range is what the other "
            f"relation gives: with V = Vs, E = {_S_RELATION} = {e_s[0] / 1e6:.1f}-"
            f"{e_s[1] / 1e6:.1f} MPa, {formula('2 (1-nu) / (1-2nu)')} = {factor:.3f} times the "
            f"P-wave-modulus relation's {e[0] / 1e6:.1f}-{e[1] / 1e6:.1f} MPa for nu = {nu:g}."
        ),
    )
    sec.compare(
        "kh_g range",
        pv_kh,
        tuple(p.kh_n_m),
        lambda: (  # kh_g grows as E (Eq. 17): the moduli that would give the printed ends
            f"The printed {pv_kh.printed} N/m would need E = "
            f"{e[0] * float(pv_kh.value[0]) / p.kh_n_m[0] / 1e6:.3g}-"  # type: ignore[index]
            f"{e[1] * float(pv_kh.value[1]) / p.kh_n_m[1] / 1e6:.3g} MPa in Eq. 17, "  # type: ignore[index]
            f"against the E range's {pv_e.printed} MPa."
        ),
    )
    printed_hi = pv_c.printed_parts[-1]
    sec.compare(
        "C_g range",
        pv_c,
        tuple(p.c_n_m_rad),
        lambda: (
            f"Eq. 17 with the paper's own upper E = {e_hi / 1e6:g} MPa, a = {a * 100:g} cm and "
            f"nu = {nu:g} gives C_g = {c_from_printed:.4g} N m/rad, which would print as "
            f"{as_printed(c_from_printed, printed_hi)}; the printed {printed_hi} does not "
            "follow from the printed inputs (a rounding in the paper)."
        ),
    )
    sec.text(
        f"The paper's E range for 'a shear wave velocity between {speed[0]:g} and "
        f"{speed[1]:g} m/s' comes out of the relation that takes rho V^2 as the P-wave "
        f"modulus; the shear-wave relation gives {factor:.2f} times more. The kh_g and C_g "
        "ranges follow from the paper's E range."
    )
    sec.table(
        ["quantity", "paper", "seislvl"],
        [
            [f"kh_g / C_g (a = {100 * a:g} cm, nu = {nu:g}) [rad/m^2]", pv_ratio.printed, ratio],
            [f"E, {_P_RELATION} [MPa]", pv_e.printed, f"{e[0] / 1e6:.1f}-{e[1] / 1e6:.1f}"],
            [
                f"E, {_S_RELATION} [MPa]",
                "(not in the paper)",
                f"{e_s[0] / 1e6:.1f}-{e_s[1] / 1e6:.1f}",
            ],
            ["kh_g [N/m]", pv_kh.printed, f"{p.kh_n_m[0]:.3g}-{p.kh_n_m[1]:.3g}"],
            ["C_g [N m/rad]", pv_c.printed, f"{p.c_n_m_rad[0]:.3g}-{p.c_n_m_rad[1]:.3g}"],
        ],
    )
    return sec


def accepted_range(result: MonteCarloResult, name: str) -> str:
    """The range the accepted draws of a Monte Carlo run span in one parameter, as
    ``"low-high"`` (two significant figures), or ``"-"`` when no draw is accepted.

    Read from the draws themselves (``result.kh_g``, ``c_g`` or ``kv_g`` where
    ``result.accepted``): the run's summary gives the ranges of kh_g and C_g only, so the
    kv_g column, looked up there, was always ``"-"``.

    Parameters
    ----------
    result : MonteCarloResult
        The run (:func:`seislvl.ground.monte_carlo`).
    name : {"kh_g", "c_g", "kv_g"}
        The parameter [N/m, N m/rad, N/m].

    Returns
    -------
    str
        The range, as a table cell.
    """
    span = _span(result, name)
    return "-" if span is None else f"{span[0]:.2g}-{span[1]:.2g}"


def _span(result: MonteCarloResult, name: str) -> list[float] | None:
    """``[min, max]`` of one parameter over the accepted draws, or None without any."""
    values = np.asarray(getattr(result, name))[result.accepted]
    return None if values.size == 0 else [float(np.min(values)), float(np.max(values))]


def _pm(value: float | None, err: float | None, fmt: str = ".3g") -> str:
    if value is None or not np.isfinite(value):
        return "-"
    return f"{value:{fmt}}" + ("" if err is None else f" +- {err:.2g}")


def inversion_section(ctx: Context) -> SectionResult:
    """Sect. 5.1.2: Monte Carlo inversions of every Table 1 row, kv_g fixed and drawn."""
    sec = SectionResult("inversion", "Sect. 5.1.2: Table 1 inversions")
    draws, draws_free = ctx.settings.inversion_draws, ctx.settings.inversion_draws_kv_free
    sigma = float(RESONANCE_SIGMA.value)  # type: ignore[arg-type]
    published = {
        PRESETS[n].measured.number: (n, PRESETS[n].config.kh_g[0], PRESETS[n].config.c_g[0])
        for n in ("fig13", "fig15")
    }
    rows, results, curve_checks = [], [], []
    fig21 = None
    delta = float("nan")
    for row in TABLE1:
        preset = get_preset(f"table1-{row.number}")
        data = (row.fx_hz, row.fy_hz)
        fixed = monte_carlo(
            preset.config, data, draws=draws, seed=row.number, progress=False, sigma_hz=sigma
        )
        free = monte_carlo(
            preset.config,
            data,
            draws=draws_free,
            seed=row.number,
            progress=False,
            sigma_hz=sigma,
            priors=Priors(kv_g=KV_G_FREE_N_M),
        )
        mc = split_half(fixed)
        delta = fixed.delta_chi2
        entry: dict[str, Any] = {
            "row": row.number,
            "kv_g_fixed": fixed.summary(),
            "kv_g_free": {**free.summary(), "accepted_kv_g_range_n_m": _span(free, "kv_g")},
            "monte_carlo_uncertainty": mc,
        }
        note = "none published"
        t = fixed.trade_off
        if t is not None:
            curve = fixed.curve_check()
            entry["curve_check"] = curve.to_dict()
            curve_checks.append((row.number, curve))
        if row.number in published and t is not None:
            name, kh, cg = published[row.number]
            f = horizontal_frequencies(
                preset.config, kh_g=[kh], c_g=[cg], kv_g=preset.config.kv_g[0]
            )
            c2 = float(chi2(f, data, sigma)[0])
            resid = t.residual(kh, cg)
            inside = fixed.contains(c2)
            entry["published_fit"] = {
                "preset": name,
                "kh_g": kh,
                "c_g": cg,
                "trade_off_residual": resid,
                "chi2": c2,
                "in_95_percent_region": inside,
            }
            note = (
                f"{name} fit: {formula('A/kh + B/C - 1')} = {resid:+.3f}, chi2 = {c2:.2g} "
                f"({'inside' if inside else 'outside'} the accepted region)"
            )
        results.append(entry)
        rows.append(
            [
                row.number,
                row.surface,
                f"{row.fx_hz}/{row.fy_hz}",
                preset.config.kv_g[0],
                _pm(fixed.chi2_min, mc["chi2_min"], ".2g"),
                _pm(t.a_n_m if t else None, mc["A_n_m"]),
                _pm(t.b_n_m_rad if t else None, mc["B_n_m_rad"]),
                f"{free.chi2_min:.2g}",
                int(fixed.accepted.sum()),
                accepted_range(fixed, "kh_g"),
                accepted_range(fixed, "c_g"),
                accepted_range(free, "kv_g"),
                note,
            ]
        )
        if row.number == FIG21_ROW:
            fig21 = free
    sec.results["table1_inversions"] = results
    pri = Priors()
    paper_draws = int(paper_value("inversion.draws").value)  # type: ignore[arg-type]
    fitted_rows = " and ".join(str(n) for n in sorted(published))
    sec.text(
        f"{draws:,} log-uniform draws per row (kh_g {pri.kh_g[0]:.0e}-{pri.kh_g[1]:.0e} N/m, "
        f"C_g {pri.c_g[0]:.0e}-{pri.c_g[1]:.0e} N m/rad, shared by the feet), sigma = "
        f"{sigma:g} Hz (Eq. 18); first with kv_g fixed by surface "
        f"({kv_g_for_surface('Floor coating'):.3g} N/m on hard floors, "
        f"{kv_g_for_surface('Sand'):.3g} N/m on sand), then with kv_g drawn too "
        f"({KV_G_FREE_N_M[0]:.0e}-{KV_G_FREE_N_M[1]:.0e} N/m, {draws_free:,} draws). The paper "
        f"drew {paper_draws:,} times. With the centre of gravity in the attachment plane kv_g "
        "hardly matters, so both fit alike; a split between the two measured frequencies "
        "comes only from the unequal leg lengths, since the feet share their ground "
        "parameters here. Any best point is one of many on the trade-off curve "
        f"{formula('A/kh_g + B/C_g = 1')}: the data fix the curve, not the point, so the table "
        "gives the curve (A, B) and the ranges the accepted draws span (chi2 <= chi2_min + "
        f"{delta:.3g}), not a best point. The +- after chi2_min, A and B is the Monte Carlo "
        "uncertainty of this run (half the difference between the two halves of the draws). "
        f"For rows {fitted_rows} the paper's fits are compared with the curve (zero: on it)."
    )
    sec.table(
        [
            "row",
            "surface",
            "measured [Hz]",
            "kv_g fixed",
            "chi2_min",
            "A [N/m]",
            "B [N m/rad]",
            "chi2_min kv free",
            "accepted draws",
            "accepted kh_g [N/m]",
            "accepted C_g [N m/rad]",
            "accepted kv_g [N/m] (kv_g drawn)",
            "published fit",
        ],
        rows,
    )
    worst = max(c.worst_residual for _, c in curve_checks)
    row_n, narrowest = min(curve_checks, key=lambda rc: rc[1].span_decades)
    sec.check(
        statement("eq19.trade_off"),
        all(c.holds for _, c in curve_checks),
        f"every row's accepted draws lie within {100 * worst:.1f} % of their fitted curve "
        f"(|{formula('A/kh + B/C - 1')}|); the narrowest, row {row_n}, spans "
        f"{narrowest.span_decades:.3f} "
        f"decades of kh_g with its {narrowest.n_accepted} accepted draws (a sample of that "
        f"size may fall {narrowest.span_shortfall:.3f} short of its distribution's span; the "
        f"limit is {narrowest.min_span_decades:g})",
        lambda: "; ".join(f"row {n}: {c.reason}" for n, c in curve_checks if not c.holds),
    )
    if fig21 is not None:
        r21 = TABLE1[FIG21_ROW - 1]
        sec.figure(
            "fig21_trade_off.png",
            f"Fig. 21 analogue: Table 1 row {FIG21_ROW}, the run with kv_g drawn too",
            trade_off_figure,
            fig21,
            f"Table 1 row {FIG21_ROW} ({r21.location} {r21.surface.lower()}), kv_g drawn too: "
            "Fig. 21 analogue",
        )
    return sec
