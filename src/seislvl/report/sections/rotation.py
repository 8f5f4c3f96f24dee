"""Report sections on rotational seismology (Sect. 5.2): phase velocity from rotation and
acceleration (Eq. 20, Fig. 23), the Table 3 calibration-error Monte Carlo (Figs. 24-26) and how
its result depends on the sensor layout.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from seislvl.frequency import (
    condition_number,
    default_layout,
    layout_variants,
    rotation_lever_arms,
    transfer_matrix,
)
from seislvl.model import eigenmodes, get_preset
from seislvl.plotting import (
    plot_calibration_spectra,
    plot_calibration_traces,
    plot_phase_velocity_histograms,
)
from seislvl.report.figures import layout_figure, rotation_figure
from seislvl.report.published import paper_value, statement
from seislvl.report.results import Context, SectionResult
from seislvl.rotation import (
    calibration_monte_carlo,
    fig24_distance_m,
    fit_phase_velocity,
    ground_motion_from_platform,
    hp3_wavefield,
    layout_sensitivity,
    lvl_motion_from_sensors,
    rotation_from_feet,
    transverse_axis,
)

__all__ = [
    "BANDS",
    "bootstrap_error",
    "calibration_section",
    "layout_section",
    "phase_velocity_section",
]

#: The two bands of Figs. 23-26 [Hz].
BANDS = ((10.0, 20.0), (30.0, 40.0))
#: Bootstrap resamples for the Monte Carlo uncertainty of a statistic of the draws.
_BOOTSTRAP = 300


def _band(b: tuple[float, float]) -> str:
    return f"{b[0]:g}-{b[1]:g} Hz"


def bootstrap_error(values: np.ndarray, statistic: Any, *, seed: int = 0) -> np.ndarray:
    """Standard deviation of ``statistic(values, axis=0)`` over bootstrap resamples of the
    draws (axis 0): the Monte Carlo uncertainty of a median or percentile of few draws."""
    v = np.asarray(values)
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, v.shape[0], (_BOOTSTRAP, v.shape[0]))
    return np.std(statistic(v[idx], axis=1), axis=0)


def _near(ctx: Context) -> Any:
    return ctx.shared("hp3_near", hp3_wavefield)  # the Fig. 24 geometry


def _calibration(ctx: Context) -> Any:
    s = ctx.settings
    return ctx.shared(
        "calibration",
        lambda: calibration_monte_carlo(
            get_preset("fig13").config,
            _near(ctx),
            draws=s.calibration_draws,
            seed=0,
            one_at_a_time_draws=s.one_at_a_time_draws,
        ),
    )


def _transverse_arm_mm(layout: Any) -> float | None:
    """Lever arm about the transverse axis (Y in the Fig. 24 geometry) [mm], None if the
    layout's matrix is singular."""
    if not float(condition_number(transfer_matrix(layout, [15.0]))[0]) < 1e10:
        return None
    return float(rotation_lever_arms(layout)[1] * 1e3)


def _rocking(config: Any) -> list[float]:
    m = eigenmodes(config)
    return [float(f) for f, lab in zip(m.frequencies_hz, m.labels, strict=True) if "rocking" in lab]


def phase_velocity_section(ctx: Context) -> SectionResult:
    """Fig. 23: Eq. 20 from the feet, from the six sensors and in the ground frame."""
    sec = SectionResult(
        "phase-velocity",
        "Sect. 5.2, Fig. 23: phase velocity from rotation and acceleration (Eq. 20)",
    )
    config = get_preset("fig13").config
    near, far = _near(ctx), hp3_wavefield(distance_m=300.0)
    d_near = fig24_distance_m()
    motion = lvl_motion_from_sensors(config, near)
    tvec = transverse_axis(near)
    rate = tvec @ motion.rotation_rate
    ground = ground_motion_from_platform(
        config, motion.acceleration, motion.rotation_rate, motion.fs_hz
    )
    rows, results, fits = [], {}, {}
    six, removed, feet = f"{d_near:.2f} m, six sensors at 100 sps", "", ""
    for b in BANDS:
        vals = {}
        for label, rec, corr in (
            ("plane wave, 300 m", far, False),
            (f"{d_near:.2f} m, uncorrected", near, False),
            (f"{d_near:.2f} m, 1/sqrt(r) corrected", near, True),
        ):
            r = rotation_from_feet(rec, geometric_correction=corr)
            vals[label] = fit_phase_velocity(
                r.transverse_rate, r.vertical_acceleration, rec.fs_hz, band_hz=b
            ).c_m_s
        fits[b] = fit_phase_velocity(rate, motion.acceleration[2], motion.fs_hz, band_hz=b)
        vals[six] = fits[b].c_m_s
        removed = f"{d_near:.2f} m, six sensors, LVL response removed"
        feet = f"{d_near:.2f} m, uncorrected"
        vals[removed] = fit_phase_velocity(
            tvec @ ground.rotation_rate, ground.acceleration[2], ground.fs_hz, band_hz=b
        ).c_m_s
        results[_band(b)] = vals
        paper = paper_value(f"phase_velocity.{b[0]:g}-{b[1]:g}")
        rows += [[_band(b), k, v, paper.printed if k == six else ""] for k, v in vals.items()]
    sec.results["phase_velocity"] = results
    lay = default_layout()
    arms = rotation_lever_arms(lay) * 1e3
    cond = float(condition_number(transfer_matrix(lay, [15.0]))[0])
    sec.results["six_sensor_inversion"] = {"lever_arm_mm": arms.tolist(), "cond_T": cond}
    rock = _rocking(config)
    c_true = near.phase_velocity
    curvature = 100 * (results[_band(BANDS[0])][feet] / c_true - 1)
    pole = paper_value("rayleigh_pole").printed
    for b in BANDS:
        paper = paper_value(f"phase_velocity.{b[0]:g}-{b[1]:g}")
        v = results[_band(b)]
        why = (
            f"The paper fitted Kedar et al.'s simulated wavefield (body and surface waves, "
            f"attenuation, Rayleigh pole about {pole} m/s), which is not available; here a pure "
            f"Rayleigh wave of {c_true:g} m/s in the Fig. 24 geometry. Eq. 20 on the platform "
            f"motion mixes the wave with the LVL's response; the ground frame gives "
            f"{v[removed]:.0f} m/s, the feet's plane fit {v[feet]:.0f} m/s "
            f"({curvature:+.0f} %: the curvature of the wavefront at {d_near:.2f} m)."
        )
        if b == BANDS[1]:
            why += (
                f" In 30-40 Hz the rocking modes ({', '.join(f'{x:.1f}' for x in rock)} Hz at "
                "the paper's kv_g = 1e6 N/m) make the platform rotate more than the ground, "
                "where Eq. 20 fails."
            )
        sec.compare(f"c, six sensors at 100 sps, {_band(b)}", paper, v[six], why)
    sec.text(
        f"Synthetic Rayleigh waves at {c_true:g} m/s from HP3 {d_near:.3f} m away in the Fig. 24 "
        "geometry (foot 1 opposite the mole; no body waves: the paper used Kedar et al.'s "
        f"simulations, Rayleigh pole {pole} m/s, and found 141 and 131 m/s). The fig13 "
        "configuration carries the sensors; its rocking modes ("
        + "/".join(f"{x:.1f}" for x in rock)
        + " Hz at kv_g = 1e6 N/m) make the LVL rotate more than the ground at 30-40 Hz, where "
        "Eq. 20 then fails. The default layout's inversion has lever arms of "
        f"{arms[0]:.1f} / {arms[1]:.1f} / {arms[2]:.1f} mm about X / Y / Z and cond(T) "
        f"{cond:.0f} at 15 Hz: the transverse axis (Y here) is barely sensed. Removing the "
        "LVL's mechanical response with the model (its response to rigid ground motion, "
        "seislvl.rotation.ground_frame) gives Eq. 20 the ground's motion: the estimate then "
        "equals the plane fit through the feet without correction, in both bands. The remaining "
        f"{curvature:+.0f} % at {d_near:.2f} m is the wavefront's curvature across the feet "
        f"(300 m away: {results[_band(BANDS[0])]['plane wave, 300 m']:.0f} m/s)."
    )
    sec.table(["band", "estimate", "c [m/s]", "paper [m/s]"], rows)
    sec.figure(
        "fig23_rotation.png",
        "Fig. 23 analogue: six-sensor estimates, 100 sps",
        rotation_figure,
        rate,
        motion.acceleration[2],
        motion.fs_hz,
        fits,
    )
    return sec


def calibration_section(ctx: Context) -> SectionResult:
    """Table 3, Figs. 24-26: the calibration-error Monte Carlo."""
    sec = SectionResult("calibration", "Table 3, Figs. 24-26: calibration errors")
    cal = _calibration(ctx)
    summ = cal.summary()
    draws = ctx.settings.calibration_draws
    arms = rotation_lever_arms(default_layout()) * 1e3
    err_median = {_band(b): bootstrap_error(v, np.median) for b, v in cal.rms_ratio.items()}
    pv_err = {
        key: {
            _band(b): bootstrap_error(v, lambda x, axis: np.percentile(x, [5, 50, 95], axis=axis).T)
            for b, v in getattr(cal, key).items()
        }
        for key in ("phase_velocity", "phase_velocity_ground")
    }
    summ["monte_carlo_uncertainty"] = {
        "rms_ratio_median": {k: v.tolist() for k, v in err_median.items()},
        "phase_velocity_p5_median_p95": {
            k: {b: e.tolist() for b, e in v.items()} for k, v in pv_err.items()
        },
        "method": f"bootstrap standard deviation over {_BOOTSTRAP} resamples of the draws",
    }
    sec.results["calibration"] = summ
    acc = [100 * v[0] for v in summ["rms_ratio_median"].values()]
    rot = [100 * v[1] for v in summ["rms_ratio_median"].values()]
    weight = cal.rotation_per_acceleration()
    rocking = ", ".join(f"{f:.1f}" for f in _rocking(get_preset("fig13").config))
    through_rotation = ("vbb_position_m", "vbb_rotation_sensitivity")
    for b, a in zip(BANDS, acc, strict=True):
        alone = {name: 100 * float(v[b][0]) for name, v in cal.one_at_a_time_by_band.items()}
        lead = sorted(alone, key=lambda k: -alone[k])[:2]
        others = [w for c, w in weight.items() if c != b]
        sec.compare(
            f"vertical acceleration RMS error, {_band(b)}",
            paper_value("calibration.acceleration"),
            a,
            f"The paper gives one value and names no band. Here, in {_band(b)}, the error is "
            f"{a:.2f} %, led by {lead[0]} ({alone[lead[0]]:.2f} % alone) and {lead[1]} "
            f"({alone[lead[1]]:.2f} %); the errors acting through the platform's rotation ("
            + ", ".join(f"{k} {alone[k]:.2f} %" for k in through_rotation)
            + f" alone) weigh with its angular acceleration per vertical acceleration, "
            f"{weight[b]:.3g} rad/m in this band against "
            + ", ".join(f"{w:.3g}" for w in others)
            + f" in the other (the rocking modes at {rocking} Hz).",
        )
    arm_of = {name: _transverse_arm_mm(lay) for name, lay in layout_variants().items()}
    scaled = "; ".join(
        f"{name}: {arm:.1f} mm, about {max(rot) * arms[1] / arm:.0f} %"
        for name, arm in arm_of.items()
        if name != "default" and arm
    )
    sec.compare(
        "transverse rotation RMS error, worst band",
        paper_value("calibration.rotation_worst"),
        max(rot),
        f"The rotation error is about the 2 mm sensor-output error over the lever arm about the "
        f"transverse axis, {arms[1]:.1f} mm in the default layout, which the paper's sources "
        "do not fix (VBB arm direction, proof-mass heights, SP positions). Scaled by the lever "
        f"arm of each layout variant: {scaled} (the layout-sensitivity section computes them).",
    )
    for b in BANDS:
        v = summ["phase_velocity"][_band(b)]
        half = 50 * (v["p95"] - v["p5"]) / v["nominal"]
        sec.compare(
            f"phase-velocity spread (half p5-p95 / no-error value), platform, {_band(b)}",
            paper_value("calibration.phase_velocity_spread"),
            half,
            "The spread follows the rotation error, which the default layout makes large "
            f"({rot[BANDS.index(b)]:.0f} % in this band); see the layout sensitivity.",
        )
    sources = summ["largest_error_sources"]
    sec.check(
        statement("sect52.sources"),
        set(sources) == {"vbb_dip_deg", "vbb_gain", "sp_gain"},
        f"the three largest, one at a time: {', '.join(sources)}",
        "The ranking of the error sources differs.",
    )
    sec.text(
        f"{draws} random draws of Table 3's errors (seed 0; the paper: 200), inverted with the "
        "nominal transfer matrix. The paper: acceleration recovered to "
        f"{paper_value('calibration.acceleration').printed} %, rotation to about 10 % in the "
        "worst case, phase velocity +-5 %, largest sources the VBB dip and the SP and VBB "
        "gains. Here the acceleration error is "
        + " and ".join(f"{a:.2f} %" for a in acc)
        + " in the two bands (compared band by band above) and the ranking of the sources is "
        + ("the same" if set(sources) == {"vbb_dip_deg", "vbb_gain", "sp_gain"} else "not")
        + ", and the transverse rotation error is several times larger: it is about 2 mm "
        "(the sensor-output error) over the lever arm, and the default layout's lever arm "
        f"about the transverse axis is {arms[1]:.1f} mm (see the layout sensitivity below). "
        "Frequencies below 1 Hz are not inverted (the VBB gravity term makes T singular "
        f"there). Largest sources: {', '.join(sources)}. Phase velocity: Eq. 20 on the "
        "platform motion, as the paper, gives "
        + " and ".join(f"{v['nominal']:.0f}" for v in summ["phase_velocity"].values())
        + " m/s without calibration errors (10-20 and 30-40 Hz); the rocking modes near 42 Hz "
        "make the platform rotate more than the ground in 30-40 Hz. With the LVL's response "
        "removed (ground motion) it gives "
        + " and ".join(f"{v['nominal']:.0f}" for v in summ["phase_velocity_ground"].values())
        + " m/s, high by the wavefront's curvature across the feet. The spread about it "
        "follows the rotation error, which the default layout makes large; the layout "
        "sensitivity below gives it for each variant, the paper's +-10 % of the true value "
        "holds in none (the no-error estimate is already about +6 %). Every median and "
        "percentile carries its Monte Carlo uncertainty (+-, bootstrap over the draws)."
    )
    sec.table(
        [
            "band",
            "vertical acceleration RMS error [%]",
            "transverse rotation [%]",
            "vertical rotation [% of transverse]",
        ],
        [
            [
                band,
                *(
                    f"{100 * x:.3g} +- {100 * e:.2g}"
                    for x, e in zip(v, err_median[band], strict=True)
                ),
            ]
            for band, v in summ["rms_ratio_median"].items()
        ],
    )
    rows = []
    for key, frame in (("phase_velocity", "platform"), ("phase_velocity_ground", "ground")):
        for band, v in summ[key].items():
            e = pv_err[key][band]
            rows.append(
                [
                    band,
                    frame,
                    f"{v['p5']:.0f} +- {e[0]:.0f}",
                    f"{v['median']:.0f} +- {e[1]:.0f}",
                    f"{v['p95']:.0f} +- {e[2]:.0f}",
                    v["nominal"],
                    v["true"],
                    ", ".join(f"{100 * x:+.0f} %" for x in v["p5_p95_relative_to_true"]),
                    ", ".join(f"{100 * x:+.0f} %" for x in v["p5_p95_relative_to_nominal"]),
                ]
            )
    sec.table(
        [
            "band",
            "motion",
            "c p5 [m/s]",
            "median",
            "p95",
            "no calibration error",
            "true",
            "p5, p95 vs true",
            "p5, p95 vs no error",
        ],
        rows,
    )
    sec.table(
        ["error (alone)", "acceleration [%]", "rotation [%]"],
        [[k, 100 * v[0], 100 * v[1]] for k, v in summ["one_at_a_time"].items()],
    )
    sec.figure(
        "fig24_calibration_spectra.png",
        "Fig. 24 analogue: signal and calibration-error spectra",
        plot_calibration_spectra,
        cal,
    )
    sec.figure(
        "fig25_calibration_traces.png",
        "Fig. 25 analogue: calibration noise in the time domain, 30-40 Hz",
        plot_calibration_traces,
        cal,
    )
    sec.figure(
        "fig26_phase_velocity.png",
        "Fig. 26 analogue: phase velocity under calibration errors, platform motion (top) "
        "and ground motion (bottom); black: true velocity",
        plot_phase_velocity_histograms,
        cal,
        frame="both",
    )
    return sec


def _layout_rows(ctx: Context) -> list[dict[str, Any]]:
    """The layout sensitivity; its default row is the calibration run's (computed once)."""
    variants = layout_variants()
    base = variants.pop("default")
    cal = _calibration(ctx)
    summ = cal.summary()
    default = {
        "variant": "default",
        "cond_T": float(condition_number(transfer_matrix(base, [15.0]))[0]),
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
        get_preset("fig13").config, _near(ctx), layouts=variants, draws=ctx.settings.layout_draws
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

    def err(row: dict, band: str) -> str:
        return "singular" if row["singular"] else f"{100 * row['rotation_error'][band]:.1f}"

    def spread(row: dict, band: str) -> str:
        if row["singular"]:
            return "-"
        lo, hi = row["ground_phase_velocity_p5_p95"][band]
        return f"{lo:.0f} to {hi:.0f}"

    sec.text(
        "The sources do not give the direction of the VBB pendulum arms, the heights of the "
        "proof masses relative to the CoG, nor which SP sits by which leg. Each row changes "
        "one of them from the default. The rotation error scales as one over the lever arm "
        "about the transverse axis; the paper's 10 % needs about 20 mm. It is reached if "
        "the VBB axes point inwards (their arms then lean outwards), if the VBB or the SP "
        "proof masses sit 5 cm above or below the centre of gravity, or without the Eq. 31 "
        "term; the vertical SP by leg 1 makes the matrix singular in this layout. The default "
        f"row is the calibration run above ({ctx.settings.calibration_draws} draws); every "
        f"variant has {ctx.settings.layout_draws} draws with the same seed, so the p5-p95 "
        "columns are rough estimates of the spread."
    )
    sec.table(
        [
            "variant",
            "cond(T)",
            "lever arm X/Y/Z [mm]",
            "rotation error 10-20 Hz [%]",
            "30-40 Hz [%]",
            "ground-frame c p5-p95, 10-20 Hz [m/s]",
            "30-40 Hz [m/s]",
        ],
        [
            [
                r["variant"],
                r["cond_T"] if not r["singular"] else "singular",
                "-" if r["singular"] else "/".join(f"{x:.1f}" for x in r["lever_arm_mm"]),
                err(r, "10-20 Hz"),
                err(r, "30-40 Hz"),
                spread(r, "10-20 Hz"),
                spread(r, "30-40 Hz"),
            ]
            for r in sens
        ],
    )
    sec.figure(
        "layout_sensitivity.png",
        "Median transverse-rotation error by layout variant (dashed: the paper's 10 %)",
        layout_figure,
        sens,
    )
    return sec
