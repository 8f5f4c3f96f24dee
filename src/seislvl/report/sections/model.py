"""Report sections on the mechanical model: Table 1, the validation ladder (Fig. 10), the modes
(Fig. 11), the sweeps (Figs. 12, 16) and the assumptions the paper leaves open (Sects. 4.1, 5.1).
"""

from __future__ import annotations

import itertools
from dataclasses import replace
from typing import Any

import numpy as np
import scipy.optimize

from seislvl.model import (
    PRESETS,
    TABLE1,
    eigenmodes,
    get_preset,
    ground_tilt,
    ladder_base,
    leg_mass_from_length,
    sweep,
    validation_ladder,
)
from seislvl.plotting import plot_ladder
from seislvl.report.figures import modes_figure, sweeps_figure
from seislvl.report.published import ladder_value, statement, table1_value
from seislvl.report.results import Context, SectionResult, percent

__all__ = [
    "FITTED",
    "fig11_section",
    "fig14_difference",
    "fig14_explanation",
    "ladder_section",
    "sweeps_section",
    "table1_preset",
    "table1_section",
]

#: Table 1 row -> the preset carrying the paper's fit of it (Figs. 13-15).
FITTED = {PRESETS[n].measured.number: n for n in ("fig13", "fig14", "fig15")}


def table1_preset(row: int) -> str:
    """The preset of a Table 1 row: the paper's fit (rows 1, 5, 6) or ``table1-N``."""
    return FITTED.get(row, f"table1-{row}")


def fig14_difference(ctx: Context) -> dict[str, Any]:
    """Why the published Fig. 14 fit misses Table 1 row 5, from the model (computed once).

    Returns the pair for every assignment of the published per-leg (kh_g, C_g) pairs to the
    legs, and the common factor on all six ground values that lifts the lower mode to the
    measured 36.1 Hz, with the upper mode it then gives.
    """

    def compute() -> dict[str, Any]:
        c = get_preset("fig14").config
        orders = {}
        for perm in itertools.permutations(range(3)):
            cc = replace(c, kh_g=tuple(c.kh_g[i] for i in perm), c_g=tuple(c.c_g[i] for i in perm))
            orders["".join(str(i + 1) for i in perm)] = eigenmodes(cc).horizontal_frequencies_hz
        low = min(TABLE1[4].fx_hz, TABLE1[4].fy_hz)

        def scaled(s: float) -> np.ndarray:
            cc = replace(c, kh_g=tuple(s * x for x in c.kh_g), c_g=tuple(s * x for x in c.c_g))
            return eigenmodes(cc).horizontal_frequencies_hz

        factor = scipy.optimize.brentq(lambda s: scaled(s)[0] - low, 1.0, 10.0, xtol=1e-4)
        best = max(orders.values(), key=lambda f: f[0])
        return {
            "orderings_hz": {k: v.tolist() for k, v in orders.items()},
            "best_lower_hz": float(best[0]),
            "scale_for_lower": float(factor),
            "upper_at_scale_hz": float(scaled(factor)[1]),
            "measured_hz": sorted((TABLE1[4].fx_hz, TABLE1[4].fy_hz)),
            "kh_g_n_m": list(c.kh_g),
            "c_g_n_m_rad": list(c.c_g),
        }

    return ctx.shared("fig14_difference", compute)


def fig14_explanation(d: dict[str, Any]) -> str:
    """The reason the Fig. 14 fit differs from Table 1 row 5, in words, from
    :func:`fig14_difference`'s numbers."""
    kh = "/".join(f"{x:.3g}" for x in d["kh_g_n_m"])
    cg = "/".join(f"{x:.3g}" for x in d["c_g_n_m_rad"])
    low, high = d["measured_hz"]
    return (
        f"The published Fig. 14 fit (per-leg kh_g {kh} N/m, C_g {cg} N m/rad) cannot give the "
        "measured pair in this model: leg 3's soft values dominate that leg's compliance "
        "(1/k = 1/kh_p + 1/kh_g + L^2/C_g), and no assignment of the three published pairs to "
        f"the legs lifts the lower mode above {d['best_lower_hz']:.1f} Hz. Scaling all six "
        f"values by {d['scale_for_lower']:.2f} brings the lower mode to {low:g} Hz but the "
        f"upper one to {d['upper_at_scale_hz']:.1f} Hz (measured {high:g}): the published set "
        "is too soft by about that factor overall and too uneven between the legs. The "
        "paper's fit presumably used a model or a leg numbering that differs from Eqs. 1-10 "
        "as printed; the preset is kept as published."
    )


def table1_section(ctx: Context) -> SectionResult:
    """Table 1: tilts from the leg lengths and the horizontal resonances of every row."""
    sec = SectionResult("table1", "Table 1: tilts and horizontal resonances")
    rows_tilt, rows_f, results = [], [], []
    for row in TABLE1:
        tilt = ground_tilt(row.leg_lengths_m)
        rows_tilt.append(
            [
                row.number,
                row.surface,
                row.tilt_x_deg,
                tilt.tilt_x_deg,
                row.tilt_y_deg,
                tilt.tilt_y_deg,
            ]
        )
        for col, model in (("tilt_x_deg", tilt.tilt_x_deg), ("tilt_y_deg", tilt.tilt_y_deg)):
            sec.compare(
                f"row {row.number} {col[:6].replace('_', ' ')}",
                table1_value(row.number, col),
                model,
                "",
            )
        name = table1_preset(row.number)
        modes = eigenmodes(get_preset(name).config)
        f1, f2 = modes.horizontal_frequencies_hz
        measured = sorted((row.fx_hz, row.fy_hz))
        rows_f.append(
            [
                row.number,
                name,
                measured[0],
                f1,
                percent(f1, measured[0]),
                measured[1],
                f2,
                percent(f2, measured[1]),
                modes.count_below(50.0),
            ]
        )
        results.append(
            {
                "row": row.number,
                "preset": name,
                "fitted_in_paper": row.number in FITTED,
                "tilt_x_deg": {"paper": row.tilt_x_deg, "model": tilt.tilt_x_deg},
                "tilt_y_deg": {"paper": row.tilt_y_deg, "model": tilt.tilt_y_deg},
                "measured_hz": measured,
                "model_hz": [f1, f2],
                "modes_below_50hz": modes.count_below(50.0),
            }
        )
        if row.number in FITTED:
            cols = sorted(("fx_hz", "fy_hz"), key=lambda c: getattr(row, c))
            why = fig14_explanation(fig14_difference(ctx)) if row.number == 5 else ""
            for which, col, model in zip(("lower", "upper"), cols, (f1, f2), strict=True):
                sec.compare(
                    f"row {row.number} ({name}), {which} resonance",
                    table1_value(row.number, col),
                    model,
                    why,
                )
    sec.results["table1"] = results
    sec.text(
        "Tilts follow from the leg lengths with leg axes on a 0.125 m circle. Frequencies: "
        "rows 1, 5, 6 use the ground parameters the paper fitted (Figs. 13-15) and are "
        "compared with the measurement within its 0.3 Hz uncertainty (Sect. 3.4); rows 2-4 "
        "have no published fit and carry the generic ground set of Fig. 12, so their "
        "differences only show how far that set is from each measurement (the inversion "
        "section fits them). Pairs are sorted (low, high); row 6 was measured on the SP axes."
    )
    sec.table(
        ["row", "surface", "tilt X paper", "tilt X model", "tilt Y paper", "tilt Y model"],
        rows_tilt,
    )
    sec.table(
        [
            "row",
            "preset",
            "f1 measured",
            "f1 model",
            "diff %",
            "f2 measured",
            "f2 model",
            "diff %",
            "modes < 50 Hz",
        ],
        rows_f,
    )
    fits = [c for c in sec.comparisons if "resonance" in c.quantity]
    sec.check(
        statement("figs13_15.fits"),
        all(c.agrees for c in fits),
        "; ".join(f"{c.quantity}: {c.model:.2f} Hz vs {c.paper.printed} Hz" for c in fits),
        "Figs. 13 and 15 are reproduced within the measurement uncertainty; Fig. 14 is not: "
        + fig14_explanation(fig14_difference(ctx)),
    )
    sec.results["fig14_difference"] = fig14_difference(ctx)
    return sec


def ladder_section(ctx: Context) -> SectionResult:
    """Fig. 10: the validation ladder with its analytic limits (Eqs. 15-16)."""
    sec = SectionResult("ladder", "Fig. 10: validation ladder")
    steps = validation_ladder()
    rows, results = [], []
    for s in steps:
        rows.append(
            [
                s.key,
                s.description,
                len(s.modes),
                s.n_zero_modes,
                s.expected_zero_modes,
                s.paper_hz or "",
                s.analytic_hz or "",
                s.vertical_mode_hz or "",
            ]
        )
        results.append(
            {
                "step": s.key,
                "description": s.description,
                "rotations": s.rotations,
                "n_modes": len(s.modes),
                "n_zero_modes": s.n_zero_modes,
                "expected_zero_modes": s.expected_zero_modes,
                "paper_hz": s.paper_hz,
                "analytic_hz": s.analytic_hz,
                "model_vertical_hz": s.vertical_mode_hz,
                "frequencies_hz": s.modes.frequencies_hz,
                "labels": list(s.modes.labels),
            }
        )
    sec.results["ladder"] = results
    light = validation_ladder(base=replace(ladder_base(), leg_masses_kg=(1e-6,) * 3))
    step = {s.key: s for s in steps}
    c_model, c_light = step["c"].vertical_mode_hz, light[2].vertical_mode_hz
    sec.results["ladder_step_c_massless_legs_hz"] = c_light
    sec.compare("step (b) vertical mode", ladder_value(step["b"]), step["b"].vertical_mode_hz)
    sec.compare(
        "step (c) vertical mode, 1 mg legs (Eq. 16's massless legs)",
        ladder_value(step["c"]),
        c_light,
    )
    sec.compare(
        "step (c) vertical mode, legs of the length law",
        ladder_value(step["c"]),
        c_model,
        "Eq. 16 assumes massless legs; the model's legs weigh "
        f"{leg_mass_from_length(step['c'].config.leg_lengths_m[0]):.3f} kg each (Table 2 "
        "length law) and move with the platform; with 1 mg legs the model "
        f"gives {c_light:.2f} Hz.",
    )
    sec.check(
        statement("ladder.a"),
        step["a"].n_zero_modes == 2,
        f"{step['a'].n_zero_modes} modes at 0 Hz, {len(step['a'].modes)} modes in all "
        "(rigid links eliminated, so no spurious finite mode)",
        "",
    )
    sec.check(
        statement("ladder.e"),
        step["e"].n_zero_modes == 0,
        f"{step['e'].n_zero_modes} modes at 0 Hz in step (e)",
        "",
    )
    sec.text(
        "5.3 kg, legs at half stroke. Rigid links are eliminated, so each step has as many "
        "modes as free DOF. Eq. 16 assumes massless legs; the model's vertical mode in step (c) "
        f"includes the legs' mass and is {percent(c_model, step['c'].paper_hz):+.2f} % from "
        f"{step['c'].paper_hz} Hz; with "
        f"1 mg legs it is {c_light:.2f} Hz."
    )
    sec.table(
        [
            "step",
            "release",
            "modes",
            "zero modes",
            "expected",
            "paper [Hz]",
            "Eq. 16 [Hz]",
            "model vertical [Hz]",
        ],
        rows,
    )
    sec.figure("fig10_ladder.png", "Fig. 10 analogue: all modes per step", plot_ladder, steps)
    return sec


def fig11_section(ctx: Context) -> SectionResult:
    """Fig. 11: the 21 modes of the fig13 preset and its two horizontal platform modes."""
    sec = SectionResult("fig11", "Fig. 11: the 21 modes and the two horizontal platform modes")
    config = get_preset("fig13").config
    modes = eigenmodes(config)
    sec.results["fig11"] = {"preset": "fig13", **modes.to_dict()}
    pair = modes.horizontal_resonances()
    i, j = pair
    sec.text(
        f"Preset fig13. Horizontal modes: {modes.frequencies_hz[i]:.2f} Hz and "
        f"{modes.frequencies_hz[j]:.2f} Hz (azimuths {modes.direction_deg[i]:.0f} and "
        f"{modes.direction_deg[j]:.0f} deg; the off-diagonal term of Table 2's inertia sets "
        "the axes of the nearly degenerate pair). "
        + (
            f"Ambiguous: {pair.reason}."
            if pair.ambiguous
            else "No other mode has a tenth of either one's share along its azimuth."
            if np.isnan(pair.margin).all()
            else "Unambiguous: " + pair.format_text().replace("\n", "; ") + "."
        )
    )
    sec.table(
        ["mode", "f [Hz]", "label", "platform share"],
        [
            [k + 1, f, lab, s]
            for k, (f, lab, s) in enumerate(
                zip(modes.frequencies_hz, modes.labels, modes.platform_share, strict=True)
            )
        ],
    )
    sec.figure(
        "fig11_modes.png",
        "Fig. 11 analogue",
        modes_figure,
        config,
        modes,
        "fig13 preset: all 21 modes",
    )
    return sec


def sweeps_section(ctx: Context) -> SectionResult:
    """Figs. 12 and 16: the horizontal pair against mass, leg length and the ground."""
    sec = SectionResult("sweeps", "Figs. 12 and 16: mass, leg length and ground parameters")
    n = ctx.settings.sweep_points
    base = get_preset("fig12").config
    names12 = ("mass", "leg-length")
    s12 = [sweep(base, p, n=n) for p in names12]
    sec.results["fig12"] = {p: s.to_dict() for p, s in zip(names12, s12, strict=True)}
    rows12 = []
    for p, s in zip(names12, s12, strict=True):
        h = s.horizontal_hz
        rows12.append(
            [p, "decrease", bool(np.all(np.diff(h, axis=0) < 0)), h[0].min(), h[-1].min()]
        )
    sec.heading("Fig. 12: frequency against mass and leg length")
    sec.text(
        "Fig. 12 parameter set (kv_g = 1e6 N/m, kh_g = 3e5 N/m, C_g = 5.73e3 N m/rad). Mass "
        "changes scale the inertia with it; leg masses and kh_p follow the length laws. The "
        "paper states that both horizontal frequencies decrease when either grows."
    )
    sec.table(
        ["parameter", "paper's trend", "model monotone", "f at start [Hz]", "f at end [Hz]"], rows12
    )
    sec.figure(
        "fig12_sweeps.png",
        "Fig. 12 analogue (grey: other modes below 100 Hz)",
        sweeps_figure,
        s12,
        11.0,
    )
    sec.check(
        statement("fig12.decrease"),
        all(r[2] for r in rows12),
        "; ".join(f"{r[0]}: {r[3]:.1f} -> {r[4]:.1f} Hz (lower mode)" for r in rows12),
        "",
    )

    names16 = ("kh_g", "kv_g", "c_g")
    s16 = [sweep(base, p, n=n) for p in names16]
    sec.results["fig16"] = {p: s.to_dict() for p, s in zip(names16, s16, strict=True)}
    rows16 = []
    for p, s in zip(names16, s16, strict=True):
        h = s.horizontal_hz
        rows16.append(
            [
                p,
                float(h.min()),
                float(h.max()),
                100 * float(h.max() - h.min()) / float(h.min()),
                int(s.branch_switch.sum()),
                100 * float(np.max(h[:, 1] / h[:, 0] - 1)),
                f"{int(s.ambiguous.sum())} of {s.values.size}",
            ]
        )
    spread = {r[0]: r[3] for r in rows16}
    sec.results["fig16_kv_g_spread_percent"] = spread["kv_g"]
    sec.heading("Fig. 16: sensitivity to the ground parameters")
    sec.text(
        "Same base set. The paper: kh_g and C_g raise the horizontal frequencies considerably, "
        f"kv_g over six decades does not change them. The model agrees: kv_g moves the pair by "
        f"{spread['kv_g']:.2f} % over the sweep, with the centre of gravity in the attachment "
        "plane (the default, see 'Centre-of-gravity height' below). Each curve is one branch: "
        "the pair is named at every value by the package's rule (gated by share, chosen by "
        "the peak a horizontal sensor sees), neighbouring values are checked to carry the same "
        "pair of mode shapes (the smaller matched MAC) and to follow the modes' own "
        "derivatives, and a step that does not is bisected to a relative 1e-9; 'branch "
        "switches' counts the jumps that survive (drawn as gaps), 'ambiguous' the values "
        "where a third resonance is within a factor of 2 of the pair."
    )
    sec.table(
        [
            "parameter",
            "min f [Hz]",
            "max f [Hz]",
            "range %",
            "branch switches",
            "max split %",
            "ambiguous values",
        ],
        rows16,
    )
    sec.figure("fig16_sensitivity.png", "Fig. 16 analogue", sweeps_figure, s16, 14.0)
    sec.check(
        statement("fig16.kv_g"),
        spread["kv_g"] < 1.0,
        f"the pair moves by {spread['kv_g']:.3f} % over kv_g = "
        f"{s16[1].values[0]:.0e}-{s16[1].values[-1]:.0e} N/m (threshold 1 %)",
        "",
    )
    sec.check(
        statement("fig16.kh_g_c_g"),
        min(spread["kh_g"], spread["c_g"]) > 10.0,
        f"range {spread['kh_g']:.0f} % over kh_g, {spread['c_g']:.0f} % over C_g (threshold 10 %)",
        "",
    )
    return sec
