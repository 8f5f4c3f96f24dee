"""Report section on what the rotation error of Sect. 5.2 depends on: the layout quantities the
sources do not give (the VBB arm direction, the proof-mass heights, which SP sits by which leg),
changed one at a time.
"""

from __future__ import annotations

from typing import Any

from seislvl.frequency import (
    condition_number,
    layout_variants,
    rotation_lever_arms,
    transfer_matrix,
)
from seislvl.model import get_preset
from seislvl.report.figures import layout_figure
from seislvl.report.published import paper_value
from seislvl.report.results import Context, SectionResult
from seislvl.report.sections.rotation import (
    BANDS,
    COND_FREQ_HZ,
    band_label,
    calibration_run,
    near_record,
)
from seislvl.rotation import layout_sensitivity

__all__ = ["layout_section"]


def _layout_rows(ctx: Context) -> list[dict[str, Any]]:
    """The layout sensitivity; its default row is the calibration run's (computed once)."""
    variants = layout_variants()
    base = variants.pop("default")
    cal = calibration_run(ctx)
    summ = cal.summary()
    default = {
        "variant": "default",
        "cond_T": float(condition_number(transfer_matrix(base, [COND_FREQ_HZ]))[0]),
        "singular": False,
        "lever_arm_mm": (rotation_lever_arms(base) * 1e3).tolist(),
        "rotation_error": {b: v[1] for b, v in summ["rms_ratio_median"].items()},
        "acceleration_error": {b: v[0] for b, v in summ["rms_ratio_median"].items()},
        "phase_velocity_p5_p95": {
            b: [v["p5"], v["p95"]] for b, v in summ["phase_velocity"].items()
        },
        "ground_phase_velocity_p5_p95": {
            b: [v["p5"], v["p95"]] for b, v in summ["phase_velocity_ground"].items()
        },
        "draws": ctx.settings.calibration_draws,
    }
    rows = layout_sensitivity(
        get_preset("fig13").config,
        near_record(ctx),
        layouts=variants,
        draws=ctx.settings.layout_draws,
    )
    for r in rows:
        r["draws"] = ctx.settings.layout_draws
    return [default, *rows]


def layout_section(ctx: Context) -> SectionResult:
    """Sect. 5.2: the rotation error against the layout quantities the sources do not give."""
    sec = SectionResult(
        "layout-sensitivity", "Sect. 5.2: what the rotation error depends on (layout sensitivity)"
    )
    sens = ctx.shared("layout_rows", lambda: _layout_rows(ctx))
    sec.results["layout_sensitivity"] = sens
    bands = [band_label(b) for b in BANDS]
    pv_rot = paper_value("calibration.rotation_worst")
    pv_spread = paper_value("calibration.phase_velocity_spread")
    paper_rot = float(pv_rot.value) / 100  # type: ignore[arg-type]
    paper_spread = float(pv_spread.value) / 100  # type: ignore[arg-type]
    true = calibration_run(ctx).true_phase_velocity

    def err(row: dict, band: str) -> str:
        return "singular" if row["singular"] else f"{100 * row['rotation_error'][band]:.1f}"

    def spread(row: dict, band: str) -> str:
        if row["singular"]:
            return "-"
        lo, hi = row["ground_phase_velocity_p5_p95"][band]
        return f"{lo:.0f} to {hi:.0f}"

    default = sens[0]
    usable = [r for r in sens if not r["singular"]]
    worst = {r["variant"]: max(r["rotation_error"].values()) for r in usable}
    needed_mm = default["lever_arm_mm"][1] * worst["default"] / paper_rot
    # the scaling behind needed_mm, checked on the variants: error x transverse lever arm
    product = [worst[r["variant"]] * r["lever_arm_mm"][1] for r in usable]
    reach = [v for v, w in worst.items() if w <= paper_rot]
    singular = [r["variant"] for r in sens if r["singular"]]
    within = [
        r["variant"]
        for r in usable
        if all(
            abs(c / true - 1) <= paper_spread
            for b in bands
            for c in r["ground_phase_velocity_p5_p95"][b]
        )
    ]
    offsets = [
        100 * (v["nominal"] / true - 1)
        for v in calibration_run(ctx).summary()["phase_velocity_ground"].values()
    ]
    sec.results["layout_sensitivity_summary"] = {
        "lever_arm_for_paper_rotation_error_mm": needed_mm,
        "rotation_error_times_arm_range_pct_mm": [100 * min(product), 100 * max(product)],
        "variants_reaching_paper_rotation_error": reach,
        "variants_singular": singular,
        "variants_within_paper_spread": within,
    }
    sec.text(
        "The sources do not give the direction of the VBB pendulum arms, the heights of the "
        "proof masses relative to the CoG, nor which SP sits by which leg. Each row changes "
        "one of them from the default. The rotation error goes as one over the lever arm "
        "about the transverse axis: over the variants below, error x arm lies within "
        f"{100 * min(product):.1f}-{100 * max(product):.1f} % mm. From the default's "
        f"{100 * worst['default']:.1f} % at {default['lever_arm_mm'][1]:.2f} mm, the paper's "
        f"{pv_rot.printed} % needs about {needed_mm:.0f} mm (extrapolated by that law). The "
        "worst band's error is within it for: "
        + (", ".join(f"{v} ({100 * worst[v]:.1f} %)" for v in reach) or "no variant")
        + "; the matrix is singular for: "
        + (", ".join(singular) or "no variant")
        + f". The paper's +-{pv_spread.printed} % of the phase velocity holds (ground frame, "
        "p5 and p95 within it of the true "
        f"{true:g} m/s in both bands) for: "
        + (", ".join(within) or "no variant")
        + "; the no-error ground-frame estimate is already "
        + " and ".join(f"{x:+.1f} %" for x in offsets)
        + f" off in {' and '.join(bands)}. The default row is the calibration run above "
        f"({ctx.settings.calibration_draws} draws); every variant has "
        f"{ctx.settings.layout_draws} draws with the same seed, so the p5-p95 columns are "
        "rough estimates of the spread."
    )
    sec.table(
        [
            "variant",
            "cond(T)",
            "lever arm X/Y/Z [mm]",
            f"rotation error {bands[0]} [%]",
            f"{bands[1]} [%]",
            f"ground-frame c p5-p95, {bands[0]} [m/s]",
            f"{bands[1]} [m/s]",
        ],
        [
            [
                r["variant"],
                r["cond_T"] if not r["singular"] else "singular",
                "-" if r["singular"] else "/".join(f"{x:.1f}" for x in r["lever_arm_mm"]),
                err(r, bands[0]),
                err(r, bands[1]),
                spread(r, bands[0]),
                spread(r, bands[1]),
            ]
            for r in sens
        ],
    )
    sec.figure(
        "layout_sensitivity.png",
        "Median transverse-rotation error by layout variant (dashed: the paper's "
        f"{pv_rot.printed} %)",
        layout_figure,
        sens,
    )
    return sec
