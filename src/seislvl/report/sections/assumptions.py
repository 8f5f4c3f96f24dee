"""Report section on what the paper leaves open about the model: Sect. 5.1's "only two modes
below 50 Hz", the height of the centre of gravity with kv_g, and kh_p (Sect. 4.1).
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from seislvl.model import (
    KH_P_EXTRACTED_N_M,
    KH_P_RETRACTED_N_M,
    TABLE1,
    eigenmodes,
    get_preset,
    kv_g_for_surface,
    mode_count_range,
)
from seislvl.report.published import paper_value, statement
from seislvl.report.results import Context, SectionResult, formula
from seislvl.report.sections.gaps import fig14_gap, fit_gap_reason
from seislvl.report.sections.model import table1_preset

__all__ = ["CG_HEIGHTS_M", "KV_G_SEARCH_N_M", "assumptions_section"]

#: Range of kv_g searched for "exactly two modes below 50 Hz" [N/m].
KV_G_SEARCH_N_M = (1e4, 1e12)
#: Heights of the centre of gravity above the attachment plane tried [m].
CG_HEIGHTS_M = (0.0, 0.01, 0.03)
#: The kv_g beyond the two surfaces' values tried with them [N/m].
KV_G_STIFF_N_M = 1e7


def assumptions_section(ctx: Context) -> SectionResult:
    """Sect. 5.1's two modes below 50 Hz, the CoG height and kv_g, and kh_p (Sect. 4.1)."""
    below_pv = paper_value("sect51.two_modes_below_hz")
    below = float(below_pv.value)  # type: ignore[arg-type]
    sec = SectionResult(
        "assumptions",
        f"Sect. 5.1: 'only two modes below {below_pv.printed} Hz' and the quantities the paper "
        "leaves open",
    )
    n = max(ctx.settings.sweep_points, 21)
    lo, hi = KV_G_SEARCH_N_M
    rows, results = [], {}
    for name in ("fig13", "fig14", "fig15", "fig12", "mars-nominal"):
        r = mode_count_range(get_preset(name).config, "kv_g", freq_hz=below, lo=lo, hi=hi, n=n)
        results[name] = {"lower_n_m": r.lower, "upper_n_m": r.upper}
        rows.append([name, "never" if r.lower is None else f"{r.lower:.3g} to {r.upper:.3g}"])
    sec.results["two_modes_below_50hz_kv_g_range"] = results
    sec.text(
        f"Range of kv_g (N/m, searched {lo:.0e}-{hi:.0e}) where exactly two modes lie below "
        f"{below:g} Hz. Where it never holds, the yaw mode (or the rocking modes) is below "
        f"{below:g} Hz too."
    )
    sec.table(["preset", "kv_g range"], rows)
    fitted = {n_: eigenmodes(get_preset(n_).config) for n_ in ("fig13", "fig15")}
    count = {n_: m.count_below(below) for n_, m in fitted.items()}
    extra = {
        n_: [
            f"{lab} {f:.1f} Hz"
            for f, lab in zip(m.frequencies_hz, m.labels, strict=True)
            if f < below and "horizontal" not in lab
        ]
        for n_, m in fitted.items()
    }
    fig13_kv = get_preset("fig13").config.kv_g[0]

    def why_two() -> str:
        lower = results["fig13"]["lower_n_m"]
        tail = (
            "it holds for no kv_g searched"
            if lower is None
            else f"it holds only for kv_g > {lower:.3g} N/m, against the fit's {fig13_kv:.3g}"
        )
        return (
            f"At the fitted ground parameters other modes lie below {below:g} Hz too ("
            + "; ".join(f"{k}: {', '.join(v)}" for k, v in extra.items() if v)
            + f"). For fig13 {tail} N/m; kv_g is not fitted in the paper, so this is reported, "
            "not tuned."
        )

    sec.check(
        statement("sect51.two_modes"),
        all(v == 2 for v in count.values()),
        "; ".join(f"{k}: {v} modes below {below:g} Hz" for k, v in count.items()),
        why_two,
    )
    f_lo, f_hi = paper_value("sect5.horizontal_range_hz").value  # type: ignore[misc]
    pairs = {
        n_: eigenmodes(get_preset(n_).config).horizontal_frequencies_hz
        for n_ in ("fig13", "fig14", "fig15")
    }
    outside = {k: p for k, p in pairs.items() if not (f_lo <= p.min() and p.max() <= f_hi)}

    def why_range() -> str:
        lead = "; ".join(
            f"the {k} fit gives {p[0]:.1f}/{p[1]:.1f} Hz, {f_lo - p.min():.1f} Hz below {f_lo:g} Hz"
            if p.min() < f_lo
            else f"The {k} fit gives {p[0]:.1f}/{p[1]:.1f} Hz, {p.max() - f_hi:.1f} Hz above "
            f"{f_hi:g} Hz"
            for k, p in outside.items()
        )
        where = f"'{sec.title}', the horizontal range of the fits"
        cause = fit_gap_reason(ctx, fig14_gap(ctx), where) if "fig14" in outside else ""
        return (lead + ". " + cause).strip()

    sec.check(
        statement("sect5.range"),
        not outside,
        "; ".join(f"{k}: {p[0]:.1f}/{p[1]:.1f} Hz" for k, p in pairs.items()),
        why_range,
    )
    _cg_height(sec)
    _kh_p(sec)
    return sec


def _cg_height(sec: SectionResult) -> None:
    """Every Table 1 row's pair against the CoG height and kv_g."""
    sand, floor = kv_g_for_surface("Sand"), kv_g_for_surface("Floor coating")
    kv_values = [sand, floor, KV_G_STIFF_N_M]
    dep: dict[str, Any] = {}
    rows = []
    for row in TABLE1:
        name = table1_preset(row.number)
        config = get_preset(name).config
        grid = {}
        for h in CG_HEIGHTS_M:
            for kv in kv_values:
                c = replace(config, cg_height_m=h, kv_g=(kv,) * 3)
                grid[f"{h}/{kv:g}"] = eigenmodes(c).horizontal_frequencies_hz.tolist()
        dep[name] = {"row": row.number, "cg_height_m/kv_g_n_m": grid}
        for h in CG_HEIGHTS_M:
            f = [grid[f"{h}/{kv:g}"] for kv in kv_values]
            low = np.array([x[0] for x in f])
            rows.append(
                [
                    row.number,
                    name,
                    h,
                    *(f"{a:.2f}/{b:.2f}" for a, b in f),
                    100 * float(np.ptp(low) / low.min()),
                ]
            )
    sec.results["cg_height_dependence"] = dep
    default_h = get_preset("fig13").config.cg_height_m
    kvs = ", ".join(f"{kv:.2g}" for kv in kv_values[:-1]) + f" and {kv_values[-1]:.2g}"
    sec.heading("Centre-of-gravity height and kv_g: what every Table 1 row depends on")
    sec.text(
        "The paper gives neither the height of the assembly's centre of gravity above the "
        "legs' attachment plane nor kv_g for the lab rows. The height couples horizontal "
        "translation to rocking, and only through it does kv_g reach the horizontal modes. "
        f"The presets' height is {default_h:g} m (the paper's statements that kv_g has no "
        "effect over six decades and 'can be selected arbitrarily' hold only there, and Eq. 3 "
        "writes the springs relative to the platform's centre of mass with no offset); the "
        f"default kv_g is the paper's {floor:.2g} N/m on hard floors and {sand:.2g} N/m "
        f"(Fig. 20) on sand. Columns: f1/f2 [Hz] for kv_g = {kvs} N/m; last column: spread "
        "of f1 over kv_g."
    )
    sec.table(
        [
            "row",
            "preset",
            "CoG height [m]",
            *(f"{kv:.2g} N/m" for kv in kv_values),
            "kv_g spread %",
        ],
        rows,
    )


def _kh_p(sec: SectionResult) -> None:
    """The paper: kh_p 'can be selected arbitrarily'.  It cannot in this model."""
    config = get_preset("fig13").config
    mid = 0.5 * (KH_P_EXTRACTED_N_M + KH_P_RETRACTED_N_M)
    values = [KH_P_EXTRACTED_N_M, mid, KH_P_RETRACTED_N_M, math.inf]
    f = [
        eigenmodes(replace(config, kh_p=(v,) * 3)).horizontal_frequencies_hz.tolist()
        for v in values
    ]
    sec.results["kh_p_dependence"] = {
        "preset": "fig13",
        "kh_p_n_m": [None if math.isinf(v) else v for v in values],
        "horizontal_frequencies_hz": f,
    }
    series = formula("1/k = 1/kh_p + 1/kh_g + L^2/C_g")
    sec.heading("Sect. 4.1: 'k_h^p can be selected arbitrarily' - not in this model")
    sec.text(
        f"Each leg is three compliances in series, {series}, so kh_p matters as much as kh_g "
        "does (this series law is also where the Eq. 19 trade-off comes from). Fig. 13 fit "
        "with kh_p fixed at the ends and the middle of Table 2's range and rigid; the default "
        "follows the leg length (Table 2 range, linear law)."
    )
    sec.table(
        ["kh_p [N/m]", "f1 [Hz]", "f2 [Hz]"],
        [["rigid" if math.isinf(v) else v, *x] for v, x in zip(values, f, strict=True)],
    )
    rise = 100 * (f[2][0] / f[0][0] - 1)
    leg = 0
    ground = 1 / config.kh_g[leg] + config.leg_lengths_m[leg] ** 2 / config.c_g[leg]
    platform = 1 / config.effective_kh_p[leg]
    sec.check(
        statement("sect41.kh_p"),
        abs(rise) < 1.0,
        f"lower mode {f[0][0]:.1f} Hz at kh_p = {values[0]:.3g} N/m, {f[2][0]:.1f} Hz at "
        f"{values[2]:.3g} N/m ({rise:+.0f} %), {f[3][0]:.1f} Hz rigid",
        lambda: (
            "By the series law of the leg the platform-leg compliance "
            f"{formula('1/kh_p')} adds to the ground's {formula('1/kh_g + L^2/C_g')}; for "
            f"fig13's leg {leg + 1} they are {platform:.3g} and {ground:.3g} m/N, "
            f"{platform / ground:.2f} to one. (The kv_g half of the statement holds with the "
            "CoG in the attachment plane, Fig. 16.)"
        ),
    )
