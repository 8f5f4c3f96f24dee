"""Report section on what the paper leaves open about the model: Sect. 5.1's "only two modes
below 50 Hz", the height of the centre of gravity with kv_g, and kh_p (Sect. 4.1).
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from seislvl.model import TABLE1, eigenmodes, get_preset, kv_g_for_surface, mode_count_range
from seislvl.report.published import statement
from seislvl.report.results import Context, SectionResult
from seislvl.report.sections.model import fig14_difference, fig14_explanation, table1_preset

__all__ = ["assumptions_section"]


def assumptions_section(ctx: Context) -> SectionResult:
    """Sect. 5.1's two modes below 50 Hz, the CoG height and kv_g, and kh_p (Sect. 4.1)."""
    sec = SectionResult(
        "assumptions",
        "Sect. 5.1: 'only two modes below 50 Hz' and the quantities the paper leaves open",
    )
    n = max(ctx.settings.sweep_points, 21)
    rows, results = [], {}
    for name in ("fig13", "fig14", "fig15", "fig12", "mars-nominal"):
        r = mode_count_range(get_preset(name).config, "kv_g", n=n)
        results[name] = {"lower_n_m": r.lower, "upper_n_m": r.upper}
        rows.append([name, "never" if r.lower is None else f"{r.lower:.3g} to {r.upper:.3g}"])
    sec.results["two_modes_below_50hz_kv_g_range"] = results
    sec.text(
        "Range of kv_g (N/m, searched 1e4-1e12) where exactly two modes lie below 50 Hz. "
        "Where it never holds, the yaw mode (or the rocking modes) is below 50 Hz too."
    )
    sec.table(["preset", "kv_g range"], rows)
    fitted = {n_: eigenmodes(get_preset(n_).config) for n_ in ("fig13", "fig15")}
    below = {n_: m.count_below(50.0) for n_, m in fitted.items()}
    extra = {
        n_: [
            f"{lab} {f:.1f} Hz"
            for f, lab in zip(m.frequencies_hz, m.labels, strict=True)
            if f < 50.0 and "horizontal" not in lab
        ]
        for n_, m in fitted.items()
    }
    sec.check(
        statement("sect51.two_modes"),
        all(v == 2 for v in below.values()),
        "; ".join(f"{k}: {v} modes below 50 Hz" for k, v in below.items()),
        "At the fitted ground parameters other modes lie below 50 Hz too ("
        + "; ".join(f"{k}: {', '.join(v)}" for k, v in extra.items())
        + f"). For fig13 the statement holds only for kv_g > {results['fig13']['lower_n_m']:.3g}"
        " N/m, above the paper's 1e6 N/m; kv_g is not fitted in the paper, so this is reported, "
        "not tuned.",
    )
    pairs = {
        n_: eigenmodes(get_preset(n_).config).horizontal_frequencies_hz
        for n_ in ("fig13", "fig14", "fig15")
    }
    sec.check(
        statement("sect5.range"),
        all(35.0 <= p.min() and p.max() <= 50.0 for p in pairs.values()),
        "; ".join(f"{k}: {p[0]:.1f}/{p[1]:.1f} Hz" for k, p in pairs.items()),
        "The fig14 fit gives 28.0/34.0 Hz: " + fig14_explanation(fig14_difference(ctx)),
    )
    _cg_height(sec)
    _kh_p(sec)
    return sec


def _cg_height(sec: SectionResult) -> None:
    """Every Table 1 row's pair against the CoG height and kv_g."""
    heights = [0.0, 0.01, 0.03]
    kv_values = [kv_g_for_surface("Sand"), kv_g_for_surface("Floor coating"), 1e7]
    dep: dict[str, Any] = {}
    rows = []
    for row in TABLE1:
        name = table1_preset(row.number)
        config = get_preset(name).config
        grid = {}
        for h in heights:
            for kv in kv_values:
                c = replace(config, cg_height_m=h, kv_g=(kv,) * 3)
                grid[f"{h}/{kv:g}"] = eigenmodes(c).horizontal_frequencies_hz.tolist()
        dep[name] = {"row": row.number, "cg_height_m/kv_g_n_m": grid}
        for h in heights:
            f = [grid[f"{h}/{kv:g}"] for kv in kv_values]
            lo = np.array([x[0] for x in f])
            rows.append(
                [
                    row.number,
                    name,
                    h,
                    *(f"{a:.2f}/{b:.2f}" for a, b in f),
                    100 * float(np.ptp(lo) / lo.min()),
                ]
            )
    sec.results["cg_height_dependence"] = dep
    sec.heading("Centre-of-gravity height and kv_g: what every Table 1 row depends on")
    sec.text(
        "The paper gives neither the height of the assembly's centre of gravity above the "
        "legs' attachment plane nor kv_g for the lab rows. The height couples horizontal "
        "translation to rocking, and only through it does kv_g reach the horizontal modes. "
        "The default height is 0 (the paper's statements that kv_g has no effect over six "
        "decades and 'can be selected arbitrarily' hold only there, and Eq. 3 writes the "
        "springs relative to the platform's centre of mass with no offset); the default kv_g "
        "is the paper's 1e6 N/m on hard floors and 5.5e5 N/m (Fig. 20) on sand. Columns: "
        "f1/f2 [Hz] for kv_g = 5.5e5, 1e6 and 1e7 N/m; last column: spread of f1 over kv_g."
    )
    sec.table(
        ["row", "preset", "CoG height [m]", "5.5e5 N/m", "1e6 N/m", "1e7 N/m", "kv_g spread %"],
        rows,
    )


def _kh_p(sec: SectionResult) -> None:
    """The paper: kh_p 'can be selected arbitrarily'.  It cannot in this model."""
    config = get_preset("fig13").config
    values = [4e5, 7.9e5, 12.5e5, math.inf]
    f = [
        eigenmodes(replace(config, kh_p=(v,) * 3)).horizontal_frequencies_hz.tolist()
        for v in values
    ]
    sec.results["kh_p_dependence"] = {
        "preset": "fig13",
        "kh_p_n_m": [None if math.isinf(v) else v for v in values],
        "horizontal_hz": f,
    }
    sec.heading("Sect. 4.1: 'k_h^p can be selected arbitrarily' - not in this model")
    sec.text(
        "Each leg is three compliances in series, 1/k = 1/kh_p + 1/kh_g + L^2/C_g, so kh_p "
        "matters as much as kh_g does (this series law is also where the Eq. 19 trade-off "
        "comes from). Fig. 13 fit with kh_p fixed over Table 2's range and rigid; the default "
        "follows the leg length (Table 2 range, linear law)."
    )
    sec.table(
        ["kh_p [N/m]", "f1 [Hz]", "f2 [Hz]"],
        [["rigid" if math.isinf(v) else v, *x] for v, x in zip(values, f, strict=True)],
    )
    rise = 100 * (f[2][0] / f[0][0] - 1)
    sec.check(
        statement("sect41.kh_p"),
        abs(rise) < 1.0,
        f"lower mode {f[0][0]:.1f} Hz at kh_p = 4e5 N/m, {f[2][0]:.1f} Hz at 12.5e5 N/m "
        f"({rise:+.0f} %), {f[3][0]:.1f} Hz rigid",
        "By the series law of the leg the platform-leg compliance 1/kh_p adds to the ground's "
        "1/kh_g + L^2/C_g; at the fitted ground values they are of the same order. (The kv_g "
        "half of the statement holds with the CoG in the attachment plane, Fig. 16.)",
    )
