"""Report sections on the mechanical model: Table 1, the validation ladder (Fig. 10), the modes
(Fig. 11), the sweeps (Figs. 12, 16) and the assumptions the paper leaves open (Sects. 4.1, 5.1).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from seislvl.model import (
    AMBIGUITY_RATIO,
    CONTENDER_SHARE,
    PRESETS,
    TABLE1,
    FitGap,
    eigenmodes,
    get_preset,
    ground_tilt,
    leg_axis_xy,
    leg_mass_from_length,
    sweep,
    validation_ladder,
)
from seislvl.model.sweeps import JUMP_WIDTH
from seislvl.model.validation import ladder_base
from seislvl.plotting import plot_ladder
from seislvl.report.figures import modes_figure, sweeps_figure
from seislvl.report.numbers import round_off
from seislvl.report.published import (
    RESONANCE_SIGMA,
    ladder_value,
    paper_value,
    statement,
    table1_value,
)
from seislvl.report.results import Context, SectionResult, percent
from seislvl.report.sections.gaps import fig14_gap, fit_gap_reason, preset_gap

__all__ = [
    "FITTED",
    "fig11_section",
    "ladder_section",
    "sweeps_section",
    "table1_preset",
    "table1_section",
]

#: Table 1 row -> the preset carrying the paper's fit of it (Figs. 13-15).
FITTED = {PRESETS[n].measured.number: n for n in ("fig13", "fig14", "fig15")}
#: Leg mass standing for Eq. 16's massless legs in the ladder [kg].
LIGHT_LEG_KG = 1e-6
#: Largest change of the pair over the kv_g sweep that counts as "not impacted" [%] (Fig. 16).
KV_G_FLAT_PERCENT = 1.0
#: Smallest range over the kh_g and C_g sweeps that counts as "considerably" [%] (Fig. 16).
GROUND_RAISE_PERCENT = 10.0
#: Other modes drawn faintly in the sweep figures below this frequency [Hz].
OTHER_MODES_BELOW_HZ = 100.0


def table1_preset(row: int) -> str:
    """The preset of a Table 1 row: the paper's fit (rows 1, 5, 6) or ``table1-N``."""
    return FITTED.get(row, f"table1-{row}")


def _missed_gaps(ctx: Context, missed: list) -> list[FitGap]:
    """The gaps of the fitted presets whose comparisons missed, each once."""
    names = {table1_preset(int(c.quantity.split()[1])) for c in missed}
    return [preset_gap(ctx, n) for n in sorted(names)]


def _off_pair(what: str, model_hz: float, measured_hz: float, cause: str) -> str:
    return (
        f"{what} is {model_hz:.2f} Hz, {model_hz - measured_hz:+.2f} Hz from the measured "
        f"{measured_hz:g} Hz. " + cause
    )


def table1_section(ctx: Context) -> SectionResult:
    """Table 1: tilts from the leg lengths and the horizontal resonances of every row."""
    sec = SectionResult("table1", "Table 1: tilts and horizontal resonances")
    below = float(paper_value("sect51.two_modes_below_hz").value)  # type: ignore[arg-type]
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
                modes.count_below(below),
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
                "modes_below_50hz": modes.count_below(below),
            }
        )
        if row.number in FITTED:
            cols = sorted(("fx_hz", "fy_hz"), key=lambda c: getattr(row, c))
            for which, col, model, meas in zip(
                ("lower", "upper"), cols, (f1, f2), measured, strict=True
            ):
                quantity = f"row {row.number} ({name}), {which} resonance"
                sec.compare(
                    quantity,
                    table1_value(row.number, col),
                    model,
                    lambda w=which, m=model, x=meas, n=name, q=quantity: _off_pair(
                        f"The model's {w} mode",
                        m,
                        x,
                        fit_gap_reason(ctx, preset_gap(ctx, n), f"'{sec.title}', {q}"),
                    ),
                )
    sec.results["table1"] = results
    radius = float(np.hypot(*leg_axis_xy()[0]))
    unfitted = [r.number for r in TABLE1 if r.number not in FITTED]
    on_sp = [r.number for r in TABLE1 if r.measured_on_sp_axes]
    sec.text(
        f"Tilts follow from the leg lengths with leg axes on a {radius:g} m circle. "
        f"Frequencies: rows {', '.join(str(n) for n in FITTED)} use the ground parameters the "
        "paper fitted (Figs. 13-15) and are compared with the measurement within its "
        f"{RESONANCE_SIGMA.printed} Hz uncertainty ({RESONANCE_SIGMA.source}); rows "
        f"{', '.join(str(n) for n in unfitted)} have no published fit and carry the generic "
        "ground set of Fig. 12, so their differences only show how far that set is from each "
        "measurement (the inversion section fits them). Pairs are sorted (low, high); "
        f"{'rows' if len(on_sp) > 1 else 'row'} {', '.join(str(n) for n in on_sp)} "
        f"{'were' if len(on_sp) > 1 else 'was'} measured on the SP axes."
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
            f"modes < {below:g} Hz",
        ],
        rows_f,
    )
    fits = [c for c in sec.comparisons if "resonance" in c.quantity]
    missed = [c for c in fits if not c.agrees]

    def why_fits() -> str:
        listed = "; ".join(
            f"{c.quantity}: {c.model:.2f} Hz against {c.paper.printed} Hz" for c in missed
        )
        return (
            f"{len(fits) - len(missed)} of the {len(fits)} fitted resonances are within the "
            f"measurement uncertainty; {listed}. "
            + " ".join(
                fit_gap_reason(ctx, g, f"'{sec.title}', the fitted resonances")
                for g in _missed_gaps(ctx, missed)
            )
        )

    sec.check(
        statement("figs13_15.fits"),
        not missed,
        "; ".join(f"{c.quantity}: {c.model:.2f} Hz vs {c.paper.printed} Hz" for c in fits),
        why_fits,
    )
    sec.results["fig14_difference"] = fig14_gap(ctx).to_dict()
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
    base = ladder_base()
    light = validation_ladder(base=replace(base, leg_masses_kg=(LIGHT_LEG_KG,) * 3))
    step = {s.key: s for s in steps}
    c_model, c_light = step["c"].vertical_mode_hz, light[2].vertical_mode_hz
    mg = f"{LIGHT_LEG_KG * 1e6:g} mg"
    sec.results["ladder_step_c_massless_legs_hz"] = c_light
    sec.compare("step (b) vertical mode", ladder_value(step["b"]), step["b"].vertical_mode_hz)
    sec.compare(
        f"step (c) vertical mode, {mg} legs (Eq. 16's massless legs)",
        ladder_value(step["c"]),
        c_light,
    )
    leg_kg = leg_mass_from_length(step["c"].config.leg_lengths_m[0])
    sec.compare(
        "step (c) vertical mode, legs of the length law",
        ladder_value(step["c"]),
        c_model,
        lambda: (
            f"Eq. 16 assumes massless legs; the model's legs weigh {leg_kg:.3f} kg each (Table "
            f"2 length law) and move with the platform, which puts the mode at "
            f"{c_model:.2f} Hz, {c_model - c_light:+.2f} Hz from the {c_light:.2f} Hz of "
            f"{mg} legs."
        ),
    )
    sec.check(
        statement("ladder.a"),
        step["a"].n_zero_modes == 2,
        f"{step['a'].n_zero_modes} modes at zero frequency, {len(step['a'].modes)} modes in "
        "all (rigid links eliminated, so no spurious finite mode)",
    )
    sec.check(
        statement("ladder.e"),
        step["e"].n_zero_modes == 0,
        f"{step['e'].n_zero_modes} modes at zero frequency in step (e)",
    )
    sec.text(
        f"{base.total_mass_kg:g} kg, legs at half stroke. Rigid links are eliminated, so each "
        "step has as many modes as free DOF. Eq. 16 assumes massless legs; the model's "
        "vertical mode in step (c) includes the legs' mass and is "
        f"{percent(c_model, step['c'].paper_hz):+.2f} % from {step['c'].paper_hz} Hz; with "
        f"{mg} legs it is {c_light:.2f} Hz."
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
    sec.figure(
        "fig10_ladder.png",
        "Fig. 10 analogue: all modes per step, on one frequency axis; open triangles on the "
        "bottom edge are the zero-frequency modes (a log axis cannot show them)",
        plot_ladder,
        steps,
    )
    return sec


def fig11_section(ctx: Context) -> SectionResult:
    """Fig. 11: the modes of the fig13 preset and its two horizontal platform modes."""
    config = get_preset("fig13").config
    modes = eigenmodes(config)
    n = len(modes.frequencies_hz)
    sec = SectionResult("fig11", f"Fig. 11: the {n} modes and the two horizontal platform modes")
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
            else f"No other mode has {CONTENDER_SHARE:g} of either one's share along its azimuth."
            if np.isnan(pair.margin).all()
            else "Unambiguous: " + pair.format_text().replace("\n", "; ") + "."
        )
    )
    sec.table(
        ["mode", "f [Hz]", "label", "platform share"],
        [
            [k + 1, f, lab, round_off(s)]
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
        f"fig13 preset: all {n} modes",
    )
    return sec


def _rises(s: object) -> str:
    """Where the lower mode of a sweep does not fall, in words."""
    h, v = s.horizontal_frequencies_hz, s.values  # type: ignore[attr-defined]
    bad = np.flatnonzero(np.diff(h, axis=0).max(axis=1) >= 0)
    k = int(bad[0])
    return (
        f"{s.parameter}: between {v[k]:.4g} and {v[k + 1]:.4g} the pair goes from "  # type: ignore[attr-defined]
        f"{h[k, 0]:.2f}/{h[k, 1]:.2f} to {h[k + 1, 0]:.2f}/{h[k + 1, 1]:.2f} Hz "
        f"({bad.size} non-decreasing step(s))"
    )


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
        h = s.horizontal_frequencies_hz
        rows12.append(
            [p, "decrease", bool(np.all(np.diff(h, axis=0) < 0)), h[0].min(), h[-1].min()]
        )
    sec.heading("Fig. 12: frequency against mass and leg length")
    sec.text(
        f"Fig. 12 parameter set (kv_g = {base.kv_g[0]:.3g} N/m, kh_g = {base.kh_g[0]:.3g} N/m, "
        f"C_g = {base.c_g[0]:.3g} N m/rad). Mass changes scale the inertia with it; leg masses "
        "and kh_p follow the length laws. The paper states that both horizontal frequencies "
        "decrease when either grows."
    )
    sec.table(
        ["parameter", "paper's trend", "model monotone", "f at start [Hz]", "f at end [Hz]"], rows12
    )
    sec.figure(
        "fig12_sweeps.png",
        f"Fig. 12 analogue (grey: other modes below {OTHER_MODES_BELOW_HZ:g} Hz)",
        sweeps_figure,
        s12,
        11.0,
        OTHER_MODES_BELOW_HZ,
    )
    sec.check(
        statement("fig12.decrease"),
        all(r[2] for r in rows12),
        "; ".join(f"{r[0]}: {r[3]:.1f} -> {r[4]:.1f} Hz (lower mode)" for r in rows12),
        lambda: "; ".join(_rises(s) for s, r in zip(s12, rows12, strict=True) if not r[2]),
    )

    names16 = ("kh_g", "kv_g", "c_g")
    s16 = [sweep(base, p, n=n) for p in names16]
    sec.results["fig16"] = {p: s.to_dict() for p, s in zip(names16, s16, strict=True)}
    rows16 = []
    for p, s in zip(names16, s16, strict=True):
        h = s.horizontal_frequencies_hz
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
        f"kv_g over six decades does not change them. In the model kv_g moves the pair by "
        f"{spread['kv_g']:.2f} % over the sweep, with the centre of gravity in the attachment "
        "plane (the default, see 'Centre-of-gravity height' below). Each curve is one branch: "
        "the pair is named at every value by the package's rule (gated by share, chosen by "
        "the peak a horizontal sensor sees), neighbouring values are checked to carry the same "
        "pair of mode shapes (the smaller matched MAC) and to follow the modes' own "
        f"derivatives, and a step that does not is bisected to a relative {JUMP_WIDTH:g}; "
        "'branch switches' counts the jumps that survive (drawn as gaps), 'ambiguous' the "
        f"values where a third resonance is within a factor of {1 / AMBIGUITY_RATIO:g} of the "
        "pair."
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
    sec.figure(
        "fig16_sensitivity.png", "Fig. 16 analogue", sweeps_figure, s16, 14.0, OTHER_MODES_BELOW_HZ
    )
    kv = s16[1].values
    sec.check(
        statement("fig16.kv_g"),
        spread["kv_g"] < KV_G_FLAT_PERCENT,
        f"the pair moves by {spread['kv_g']:.3f} % over kv_g = {kv[0]:.0e}-{kv[-1]:.0e} N/m "
        f"(threshold {KV_G_FLAT_PERCENT:g} %)",
        lambda: (
            f"over kv_g = {kv[0]:.0e}-{kv[-1]:.0e} N/m the lower mode goes from "
            f"{s16[1].horizontal_frequencies_hz[0, 0]:.2f} to "
            f"{s16[1].horizontal_frequencies_hz[-1, 0]:.2f} Hz: kv_g "
            "reaches the horizontal modes through the height of the centre of gravity "
            f"({base.cg_height_m:g} m here)"
        ),
    )
    sec.check(
        statement("fig16.kh_g_c_g"),
        min(spread["kh_g"], spread["c_g"]) > GROUND_RAISE_PERCENT,
        f"range {spread['kh_g']:.0f} % over kh_g, {spread['c_g']:.0f} % over C_g (threshold "
        f"{GROUND_RAISE_PERCENT:g} %)",
        lambda: "; ".join(
            f"{r[0]}: the pair spans {r[1]:.2f}-{r[2]:.2f} Hz over the sweep"
            for r in rows16
            if r[0] != "kv_g" and r[3] <= GROUND_RAISE_PERCENT
        ),
    )
    return sec
