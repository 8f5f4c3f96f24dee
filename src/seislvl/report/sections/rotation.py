"""Report sections on rotational seismology (Sect. 5.2): phase velocity from rotation and
acceleration (Eq. 20, Fig. 23) and the Table 3 calibration-error Monte Carlo (Figs. 24-26); how
its result depends on the sensor layout is :mod:`seislvl.report.sections.layout`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from seislvl.defaults import CALIBRATION_BANDS_HZ
from seislvl.frequency import (
    condition_number,
    default_layout,
    rotation_lever_arms,
    transfer_matrix,
)
from seislvl.model import eigenmodes, get_preset
from seislvl.plotting import (
    plot_calibration_spectra,
    plot_calibration_traces,
    plot_phase_velocity_histograms,
)
from seislvl.plotting.rotation import ERROR_BAND_PERCENTILES, SPECTRUM_BINS_PER_DECADE
from seislvl.report.figures import rotation_figure
from seislvl.report.numbers import percent_text
from seislvl.report.published import paper_value, statement
from seislvl.report.results import Comparison, Context, SectionResult, formula
from seislvl.rotation import (
    BOOTSTRAP_RESAMPLES,
    MIN_INVERSION_FREQ_HZ,
    bootstrap_error,
    calibration_monte_carlo,
    fig24_distance_m,
    fit_phase_velocity,
    ground_motion_from_platform,
    hp3_wavefield,
    lvl_motion_from_sensors,
    rotation_from_feet,
    transverse_axis,
)
from seislvl.rotation.phase_velocity import band_pass

__all__ = [
    "BANDS",
    "CALIBRATION_SEED",
    "COND_FREQ_HZ",
    "FAR_DISTANCE_M",
    "band_label",
    "calibration_run",
    "calibration_section",
    "near_record",
    "phase_velocity_section",
]

#: The two bands of Figs. 23-26 [Hz] (the library's default, :mod:`seislvl.defaults`).
BANDS = CALIBRATION_BANDS_HZ
#: Distance of the plane-wave reference record [m].
FAR_DISTANCE_M = 300.0
#: Frequency of the condition number and lever arms of the six-sensor inversion [Hz] (that of
#: :func:`seislvl.rotation.layout_sensitivity`).
COND_FREQ_HZ = 15.0
#: Condition number above which a layout's inversion counts as singular.
SINGULAR_COND = 1e10
#: Seed of the calibration Monte Carlo.
CALIBRATION_SEED = 0
#: The error sources the paper names as the largest (Sect. 5.2): the VBB dip, the SP and VBB
#: gains (Table 3's names).
PAPER_SOURCES = {"vbb_dip_deg", "vbb_gain", "sp_gain"}


def band_label(b: tuple[float, float]) -> str:
    """``"10-20 Hz"``: a band as the results name it."""
    return f"{b[0]:g}-{b[1]:g} Hz"


def near_record(ctx: Context) -> Any:
    """The HP3 record in the Fig. 24 geometry (computed once per run)."""
    return ctx.shared("hp3_near", hp3_wavefield)  # the Fig. 24 geometry


def calibration_run(ctx: Context) -> Any:
    """The Table 3 calibration Monte Carlo of the default layout (computed once per run)."""
    s = ctx.settings
    return ctx.shared(
        "calibration",
        lambda: calibration_monte_carlo(
            get_preset("fig13").config,
            near_record(ctx),
            draws=s.calibration_draws,
            seed=CALIBRATION_SEED,
            one_at_a_time_draws=s.one_at_a_time_draws,
            phase_bands=BANDS,
        ),
    )


def _rocking(config: Any) -> list[float]:
    m = eigenmodes(config)
    return [float(f) for f, lab in zip(m.frequencies_hz, m.labels, strict=True) if "rocking" in lab]


def _rms(x: np.ndarray, fs: float, band: tuple[float, float]) -> float:
    return float(np.sqrt(np.mean(band_pass(x, fs, band) ** 2)))


def phase_velocity_section(ctx: Context) -> SectionResult:
    """Fig. 23: Eq. 20 from the feet, from the six sensors and in the ground frame."""
    sec = SectionResult(
        "phase-velocity",
        "Sect. 5.2, Fig. 23: phase velocity from rotation and acceleration (Eq. 20)",
    )
    config = get_preset("fig13").config
    near, far = near_record(ctx), hp3_wavefield(distance_m=FAR_DISTANCE_M)
    d_near = fig24_distance_m()
    motion = lvl_motion_from_sensors(config, near)
    tvec = transverse_axis(near)
    rate = tvec @ motion.rotation_rate
    ground = ground_motion_from_platform(
        config, motion.acceleration, motion.rotation_rate, motion.fs_hz
    )
    plane = f"plane wave, {FAR_DISTANCE_M:g} m"
    feet = f"{d_near:.2f} m, uncorrected"
    six = f"{d_near:.2f} m, six sensors at {motion.fs_hz:g} sps"
    removed = f"{d_near:.2f} m, six sensors, LVL response removed"
    rows, results, fits, rocking_ratio = [], {}, {}, {}
    for b in BANDS:
        vals = {}
        for label, rec, corr in (
            (plane, far, False),
            (feet, near, False),
            (f"{d_near:.2f} m, {formula('1/sqrt(r)')} corrected", near, True),
        ):
            r = rotation_from_feet(rec, geometric_correction=corr)
            vals[label] = fit_phase_velocity(
                r.transverse_rate, r.vertical_acceleration, rec.fs_hz, band_hz=b
            ).c_m_s
        fits[b] = fit_phase_velocity(rate, motion.acceleration[2], motion.fs_hz, band_hz=b)
        vals[six] = fits[b].c_m_s
        vals[removed] = fit_phase_velocity(
            tvec @ ground.rotation_rate, ground.acceleration[2], ground.fs_hz, band_hz=b
        ).c_m_s
        results[band_label(b)] = vals
        rocking_ratio[b] = _rms(rate, motion.fs_hz, b) / _rms(
            tvec @ ground.rotation_rate, ground.fs_hz, b
        )
        paper = paper_value(f"phase_velocity.{b[0]:g}-{b[1]:g}")
        rows += [[band_label(b), k, v, paper.printed if k == six else ""] for k, v in vals.items()]
    sec.results["phase_velocity"] = results
    sec.results["platform_over_ground_rotation"] = {
        band_label(b): v for b, v in rocking_ratio.items()
    }
    lay = default_layout()
    arms = rotation_lever_arms(lay) * 1e3
    cond = float(condition_number(transfer_matrix(lay, [COND_FREQ_HZ]))[0])
    sec.results["six_sensor_inversion"] = {"lever_arm_mm": arms.tolist(), "cond_T": cond}
    rock = _rocking(config)
    kv = config.kv_g[0]
    c_true = near.phase_velocity
    curvature = {b: 100 * (results[band_label(b)][feet] / c_true - 1) for b in BANDS}
    pole = paper_value("rayleigh_pole").printed
    far_foot = 1 + int(np.argmax(np.hypot(*(near.feet_xy - near.source_xy).T)))
    found = [paper_value(f"phase_velocity.{b[0]:g}-{b[1]:g}") for b in BANDS]
    verdicts = {}
    for b, paper in zip(BANDS, found, strict=True):
        v = results[band_label(b)]

        def why(b: tuple[float, float] = b, v: dict = v) -> str:
            return (
                f"In {band_label(b)}: the paper fitted Kedar et al.'s simulated wavefield "
                "(body and surface waves, attenuation, Rayleigh pole about "
                f"{pole} m/s), which is not "
                f"available; here a pure Rayleigh wave of {c_true:g} m/s in the Fig. 24 "
                f"geometry. Eq. 20 on the platform motion gives {v[six]:.1f} m/s, mixing the "
                "wave with the LVL's response: the platform rotates "
                f"{rocking_ratio[b]:.2f} times as much as the ground in this band (rocking "
                f"modes at {', '.join(f'{x:.1f}' for x in rock)} Hz with kv_g = {kv:.3g} N/m). "
                f"The ground frame gives {v[removed]:.1f} m/s, the feet's plane fit "
                f"{v[feet]:.1f} m/s ({curvature[b]:+.1f} %: the curvature of the wavefront at "
                f"{d_near:.2f} m)."
            )

        verdicts[b] = sec.compare(
            f"c, six sensors at {motion.fs_hz:g} sps, {band_label(b)}", paper, v[six], why
        )
    same = max(
        abs(results[band_label(b)][removed] / results[band_label(b)][feet] - 1) for b in BANDS
    )
    sec.text(
        f"Synthetic Rayleigh waves at {c_true:g} m/s from HP3 {d_near:.3f} m away in the Fig. 24 "
        f"geometry (foot {far_foot} opposite the mole; no body waves: the paper used Kedar et "
        "al.'s "
        f"simulations, Rayleigh pole {pole} m/s, and found "
        + " and ".join(
            f"{p.printed} m/s in {band_label(b)}" for p, b in zip(found, BANDS, strict=True)
        )
        + "). The fig13 configuration carries the sensors; its rocking modes ("
        + "/".join(f"{x:.1f}" for x in rock)
        + f" Hz at kv_g = {kv:.3g} N/m) make the platform rotate "
        + " and ".join(f"{rocking_ratio[b]:.2f} times" for b in BANDS)
        + f" as much as the ground in {' and '.join(band_label(b) for b in BANDS)}; Eq. 20 on the "
        "platform motion then "
        + "; ".join(
            f"{'agrees with' if verdicts[b].agrees else 'differs from'} the paper in "
            f"{band_label(b)} ({verdicts[b].model:.1f} m/s)"
            for b in BANDS
        )
        + ". The default layout's inversion has lever arms of "
        f"{arms[0]:.1f} / {arms[1]:.1f} / {arms[2]:.1f} mm about X / Y / Z and cond(T) "
        f"{cond:.0f} at {COND_FREQ_HZ:g} Hz: the transverse axis (Y here) is barely sensed. "
        "Removing the LVL's mechanical response with the model (its response to rigid ground "
        "motion, seislvl.rotation.ground_frame) gives Eq. 20 the ground's motion: the "
        "estimate then equals the plane fit through the feet without correction to "
        f"{100 * same:.2f} % in both bands. The remaining "
        + " and ".join(f"{curvature[b]:+.1f} %" for b in BANDS)
        + f" at {d_near:.2f} m is the wavefront's curvature across the feet ({FAR_DISTANCE_M:g} m "
        "away: " + " and ".join(f"{results[band_label(b)][plane]:.1f} m/s" for b in BANDS) + ")."
    )
    sec.table(["band", "estimate", "c [m/s]", "paper [m/s]"], rows)
    sec.figure(
        "fig23_rotation.png",
        f"Fig. 23 analogue: six-sensor estimates, {motion.fs_hz:g} sps",
        rotation_figure,
        rate,
        motion.acceleration[2],
        motion.fs_hz,
        fits,
    )
    return sec


def _percentiles(x: np.ndarray, axis: int) -> np.ndarray:
    """p5, p50, p95 of ``x`` along ``axis``, on a new last axis."""
    return np.moveaxis(np.percentile(x, [5, 50, 95], axis=axis), 0, -1)


def _uncertainties(cal: Any) -> tuple[dict, dict]:
    """Bootstrap uncertainties of the medians of the RMS ratios and of the phase-velocity
    percentiles, per band."""
    err_median = {band_label(b): bootstrap_error(v, np.median) for b, v in cal.rms_ratio.items()}
    pv_err = {
        key: {band_label(b): bootstrap_error(v, _percentiles) for b, v in getattr(cal, key).items()}
        for key in ("phase_velocity", "phase_velocity_ground")
    }
    return err_median, pv_err


def calibration_section(ctx: Context) -> SectionResult:
    """Table 3, Figs. 24-26: the calibration-error Monte Carlo."""
    sec = SectionResult("calibration", "Table 3, Figs. 24-26: calibration errors")
    cal = calibration_run(ctx)
    summ = cal.summary()
    draws = ctx.settings.calibration_draws
    arms = rotation_lever_arms(default_layout()) * 1e3
    err_median, pv_err = _uncertainties(cal)
    summ["monte_carlo_uncertainty"] = {
        "rms_ratio_median": {k: v.tolist() for k, v in err_median.items()},
        "phase_velocity_p5_median_p95": {
            k: {b: e.tolist() for b, e in v.items()} for k, v in pv_err.items()
        },
        "method": f"bootstrap standard deviation over {BOOTSTRAP_RESAMPLES} resamples of the draws",
    }
    sec.results["calibration"] = summ
    acc = [100 * v[0] for v in summ["rms_ratio_median"].values()]
    rot = [100 * v[1] for v in summ["rms_ratio_median"].values()]
    weight = cal.rotation_per_acceleration()
    rocking = ", ".join(f"{f:.1f}" for f in _rocking(get_preset("fig13").config))
    through_rotation = ("vbb_position_m", "vbb_rotation_sensitivity")
    pv_acc = paper_value("calibration.acceleration")
    pv_rot = paper_value("calibration.rotation_worst")
    pv_spread = paper_value("calibration.phase_velocity_spread")
    acc_cmp: list[Comparison] = []
    for b, a in zip(BANDS, acc, strict=True):
        alone = {name: 100 * float(v[b][0]) for name, v in cal.one_at_a_time_by_band.items()}
        lead = sorted(alone, key=lambda k: -alone[k])[:2]
        others = [w for c, w in weight.items() if c != b]
        acc_cmp.append(
            sec.compare(
                f"vertical acceleration RMS error, {band_label(b)}",
                pv_acc,
                a,
                lambda b=b, a=a, alone=alone, lead=lead, others=others: (
                    f"The paper gives one value and names no band. Here, in {band_label(b)}, the "
                    f"error is {a:.2f} %, led by {lead[0]} ({alone[lead[0]]:.2f} % alone) and "
                    f"{lead[1]} ({alone[lead[1]]:.2f} %); the errors acting through the "
                    "platform's rotation ("
                    + ", ".join(f"{k} {alone[k]:.2f} %" for k in through_rotation)
                    + " alone) weigh with its angular acceleration per vertical acceleration, "
                    f"{weight[b]:.3g} rad/m in this band against "
                    + ", ".join(f"{w:.3g}" for w in others)
                    + f" in the other (the rocking modes at {rocking} Hz)."
                ),
            )
        )
    worst = max(rot)
    worst_band = BANDS[rot.index(worst)]
    # the rotation's part of the sensors' outputs: angular acceleration x lever arm, per
    # vertical acceleration (what a calibration error of the outputs is divided by)
    share = {b: weight[b] * arms[1] / 1e3 for b in BANDS}
    rot_alone = {n: 100 * float(v[worst_band][1]) for n, v in cal.one_at_a_time_by_band.items()}
    rot_lead = sorted(rot_alone, key=lambda k: -rot_alone[k])[:3]

    def why_rotation() -> str:
        return (
            f"In {band_label(worst_band)} the platform's rotation moves the sensors by its "
            f"angular acceleration times the lever arm about the transverse axis, "
            f"{weight[worst_band]:.3g} rad/m x {arms[1]:.2f} mm = {100 * share[worst_band]:.2g} "
            "% of their vertical acceleration (default layout; the paper's sources do not fix "
            "the arm: VBB arm direction, proof-mass heights, SP positions), against "
            + ", ".join(
                f"{100 * share[b]:.2g} % in {band_label(b)}" for b in BANDS if b != worst_band
            )
            + ". Calibration errors of the outputs of that order are divided by it: alone, "
            + ", ".join(f"{k} gives {rot_alone[k]:.1f} %" for k in rot_lead)
            + " of rotation error there (the layout-sensitivity section measures other arms)."
        )

    rot_cmp = sec.compare("transverse rotation RMS error, worst band", pv_rot, worst, why_rotation)
    for k, b in enumerate(BANDS):
        v = summ["phase_velocity"][band_label(b)]
        half = 50 * (v["p95"] - v["p5"]) / v["nominal"]
        sec.compare(
            f"phase-velocity spread (half p5-p95 / no-error value), platform, {band_label(b)}",
            pv_spread,
            half,
            lambda b=b, v=v, half=half, r=rot[k]: (
                f"In {band_label(b)} the draws span {v['p5']:.0f} to {v['p95']:.0f} m/s about the "
                f"no-error {v['nominal']:.1f} m/s (half-width {half:.0f} %): Eq. 20 divides "
                f"by the rotation, whose error is {r:.1f} % in this band with the default "
                f"layout's {arms[1]:.2f} mm lever arm; see the layout sensitivity."
            ),
        )
    sources = summ["largest_error_sources"]
    first = cal.one_at_a_time
    ranked = sorted(first, key=lambda e: -first[e][1])

    def why_sources() -> str:
        missing = sorted(PAPER_SOURCES - set(sources))
        return (
            f"One at a time, in {band_label(BANDS[0])}, the transverse rotation error is "
            "largest for "
            + ", ".join(f"{e} ({100 * first[e][1]:.1f} %)" for e in sources)
            + "; the paper's "
            + ", ".join(
                f"{e} ranks {ranked.index(e) + 1} ({100 * first[e][1]:.1f} %)" for e in missing
            )
            + f" of {len(ranked)}."
        )

    src = sec.check(
        statement("sect52.sources"),
        set(sources) == PAPER_SOURCES,
        f"the three largest, one at a time: {', '.join(sources)}",
        why_sources,
    )
    nominal = {k: v["nominal"] for k, v in summ["phase_velocity"].items()}
    nominal_ground = {k: v["nominal"] for k, v in summ["phase_velocity_ground"].items()}
    true = cal.true_phase_velocity
    n_agree = sum(c.agrees for c in acc_cmp)
    sec.text(
        f"{draws} random draws of Table 3's errors (seed {CALIBRATION_SEED}; the paper: "
        f"{paper_value('calibration.draws').printed}), inverted with the nominal transfer "
        f"matrix. The paper: acceleration recovered to {pv_acc.printed} %, rotation to about "
        f"{pv_rot.printed} % in the worst case, phase velocity +-{pv_spread.printed} %, largest "
        "sources the VBB dip and the SP and VBB gains. Here the acceleration error is "
        + " and ".join(f"{a:.2f} % in {band_label(b)}" for a, b in zip(acc, BANDS, strict=True))
        + f": {n_agree} of the {len(acc_cmp)} bands within the paper's tolerance. The "
        f"transverse rotation error is {worst:.1f} % in the worst band ({rot_cmp.status}: "
        f"{worst / float(pv_rot.value):.1f} times the paper's): there the rotation moves the "  # type: ignore[arg-type]
        f"sensors by only {100 * share[worst_band]:.2g} % of their vertical acceleration over "
        f"the default layout's lever arm about the transverse axis, {arms[1]:.2f} mm (see the "
        "layout sensitivity below). The largest sources, one at a "
        f"time, are {', '.join(sources)}: the paper's statement {src.status}. Frequencies "
        f"below {MIN_INVERSION_FREQ_HZ:g} Hz are not inverted (the VBB gravity term makes T "
        "singular there). Phase velocity: Eq. 20 on the platform motion, as the paper, gives "
        + " and ".join(f"{c:.1f} m/s in {k}" for k, c in nominal.items())
        + f" without calibration errors (the rocking modes at {rocking} Hz move the platform). "
        "With the LVL's response removed (ground motion) it gives "
        + " and ".join(
            f"{c:.1f} m/s ({100 * (c / true - 1):+.1f} % from the true {true:g})"
            for c in nominal_ground.values()
        )
        + ", high by the wavefront's curvature across the feet. The spread about it follows "
        "the rotation error, which the default layout makes large; the layout sensitivity "
        "below gives it for each variant. Every median and percentile carries its Monte Carlo "
        f"uncertainty (+-, bootstrap over the draws, {BOOTSTRAP_RESAMPLES} resamples)."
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
                    ", ".join(
                        f"{percent_text(100 * x, sign=True)} %"
                        for x in v["p5_p95_relative_to_true"]
                    ),
                    ", ".join(
                        f"{percent_text(100 * x, sign=True)} %"
                        for x in v["p5_p95_relative_to_nominal"]
                    ),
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
        "Fig. 24 analogue: Fourier amplitude spectra of the signal and of the calibration "
        f"error (median and {ERROR_BAND_PERCENTILES[0]:g}-{ERROR_BAND_PERCENTILES[1]:g} % of "
        f"the draws), RMS in bins of equal log width, {SPECTRUM_BINS_PER_DECADE:g} per decade",
        plot_calibration_spectra,
        cal,
    )
    sec.figure(
        "fig25_calibration_traces.png",
        f"Fig. 25 analogue: calibration noise in the time domain, {band_label(BANDS[-1])}",
        plot_calibration_traces,
        cal,
        band_hz=BANDS[-1],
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
