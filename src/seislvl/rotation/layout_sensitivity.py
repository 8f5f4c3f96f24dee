"""The calibration Monte Carlo for each variant of the sensor layout (Sect. 5.2): how much the
unstated layout quantities (VBB arm direction, proof-mass heights, SP positions) move the
recovered rotation."""

from __future__ import annotations

from typing import Any

from seislvl.frequency import SensorLayout, transfer_matrix
from seislvl.model import LVLConfig
from seislvl.rotation.calibration import calibration_monte_carlo
from seislvl.rotation.hp3 import HP3Record

__all__ = ["layout_sensitivity"]


def layout_sensitivity(
    config: LVLConfig,
    record: HP3Record,
    *,
    layouts: dict[str, SensorLayout] | None = None,
    draws: int = 40,
    seed: int | None = 0,
) -> list[dict[str, Any]]:
    """The calibration Monte Carlo for each layout variant (Sect. 5.2).

    Parameters
    ----------
    config, record
        As for :func:`calibration_monte_carlo`.
    layouts
        Name -> layout; default :func:`seislvl.frequency.layout_variants` (the default
        layout with one unstated quantity changed at a time).
    draws, seed
        Per variant (seed 0 by default: every variant sees the same error draws).

    Returns
    -------
    list of dict
        Per variant: ``variant``, ``cond_T`` and ``lever_arm_mm`` (X, Y, Z) at 15 Hz,
        ``rotation_error`` and ``acceleration_error`` (median RMS ratios per band), the
        phase-velocity ``p5``/``p95`` per band, and ``singular`` with ``rotation_error`` None
        where the transfer matrix cannot be inverted.
    """
    from seislvl.frequency import condition_number, layout_variants, rotation_lever_arms

    layouts = layout_variants() if layouts is None else layouts
    rows = []
    for name, layout in layouts.items():
        cond = float(condition_number(transfer_matrix(layout, [15.0]))[0])
        row: dict[str, Any] = {"variant": name, "cond_T": cond, "singular": not cond < 1e10}
        if row["singular"]:
            row.update(lever_arm_mm=None, rotation_error=None, acceleration_error=None)
            rows.append(row)
            continue
        res = calibration_monte_carlo(
            config, record, layout=layout, draws=draws, seed=seed, one_at_a_time_draws=1,
            force=True,  # the variant's condition number is reported beside its errors
        )  # fmt: skip
        summ = res.summary()
        row["lever_arm_mm"] = (rotation_lever_arms(layout) * 1e3).tolist()
        row["rotation_error"] = {b: v[1] for b, v in summ["rms_ratio_median"].items()}
        row["acceleration_error"] = {b: v[0] for b, v in summ["rms_ratio_median"].items()}
        row["phase_velocity_p5_p95"] = {
            b: [v["p5"], v["p95"]] for b, v in summ["phase_velocity"].items()
        }
        row["ground_phase_velocity_p5_p95"] = {
            b: [v["p5"], v["p95"]] for b, v in summ["phase_velocity_ground"].items()
        }
        rows.append(row)
    return rows
