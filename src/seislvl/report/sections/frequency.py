"""Report sections on frequency responses and the instrument: the transfer functions of
Figs. 13-15, the 6 x 6 transfer matrix of Eq. 22 and the SEIS decimation of Sect. 6.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np
import scipy.signal

from seislvl.frequency import (
    SingularFrequency,
    condition_number,
    default_layout,
    frequency_response,
    layout_from_inventory,
    refined_peak,
    singular_frequencies,
    transfer_matrix,
)
from seislvl.frequency.peaks import PEAK_XTOL_HZ
from seislvl.model import eigenmodes, get_preset
from seislvl.report.figures import condition_figure, decimation_figure, transfer_figure
from seislvl.report.published import paper_value, statement, table1_value
from seislvl.report.results import Context, SectionResult, formula, percent
from seislvl.report.sections.gaps import fit_gap_reason, preset_gap
from seislvl.response import (
    apply_lvl_response,
    channel_lvl_response,
    decimate_like_seis,
    fir_stages,
    read_channel_response,
)

__all__ = [
    "COND_AT_HZ",
    "PEAK_BAND_HZ",
    "TRANSFER_BAND_HZ",
    "decimation_section",
    "transfer_matrix_section",
    "transfer_section",
]

#: Frequencies of the transfer functions of Figs. 13-15 [Hz].
TRANSFER_BAND_HZ = (5.0, 100.0)
#: Frequencies of the condition-number table of Eq. 22 [Hz].
COND_AT_HZ = (10.0, 40.0)
#: Band where the decimated spectra are searched for a peak (Sect. 6) [Hz].
PEAK_BAND_HZ = (5.0, 45.0)
#: Length of the white-noise record of Sect. 6 [s].
DECIMATION_RECORD_S = 120.0
#: Sect. 6 check: the FIR leaves no peak (PSD peak / median below this) ...
FIR_PEAK_MAX = 10.0
#: ... while picking samples aliases the resonance (peak / median above this) ...
ALIAS_PEAK_MIN = 100.0
#: ... at the folded frequency, within this [Hz].
ALIAS_TOL_HZ = 1.0


def _folded(f_hz: float, fs_hz: float) -> float:
    """Where a frequency lands after sampling at ``fs_hz`` (folded into 0 to Nyquist)."""
    a = f_hz % fs_hz
    return fs_hz - a if a > fs_hz / 2 else a


def _peak_phase_deg(response: Any, f_hz: float) -> float:
    return float(np.degrees(np.angle(response(np.array([f_hz])))[0]))


def transfer_section(ctx: Context) -> SectionResult:
    """Figs. 13-15: gain and phase of the fitted presets, the peaks against Table 1."""
    sec = SectionResult("transfer", "Figs. 13-15: transfer functions of the fitted presets")
    f = np.linspace(*TRANSFER_BAND_HZ, ctx.settings.transfer_points)
    results: dict[str, Any] = {}
    rows, panels, phases = [], [], []
    for name in ("fig13", "fig14"):
        preset = get_preset(name)
        row_number = preset.measured.number
        outputs = ("platform x", "platform y")
        tf = frequency_response(preset.config, f)
        inputs = ("ground x", "ground y")
        curves, peaks, gains = [], [], []
        for out, inp, col in zip(outputs, inputs, ("fx_hz", "fy_hz"), strict=True):
            h = tf.get(out, inp)

            def response(
                ff: np.ndarray, o: str = out, i: str = inp, c: object = preset.config
            ) -> np.ndarray:
                return frequency_response(c, ff).get(o, i)

            pk = refined_peak(f, np.abs(h), lambda ff, r=response: np.abs(r(ff)))
            phases.append(_peak_phase_deg(response, pk))
            measured = getattr(preset.measured, col)
            peaks.append(pk)
            gains.append(float(np.abs(h).max()))
            curves.append(
                {"label": f"{out} / {inp}", "values": h, "measured_hz": measured, "peak_hz": pk}
            )
            rows.append([name, out[-1], measured, pk, percent(pk, measured), gains[-1]])
            quantity = f"{name} peak of {out} / {inp}"

            def why(
                p: float = pk, m: float = measured, n: str = name, q: str = quantity,
                label: str = f"{out} / {inp}",
            ) -> str:  # fmt: skip
                return (
                    f"The gain of {label} peaks at {p:.2f} Hz, {p - m:+.2f} Hz from the "
                    f"measured {m:g} Hz. "
                    + fit_gap_reason(ctx, preset_gap(ctx, n), f"'{sec.title}', {q}")
                )

            sec.compare(quantity, table1_value(row_number, col), pk, why)
        results[name] = {
            "peak_hz": peaks,
            "peak_gain": gains,
            "measured_hz": [preset.measured.fx_hz, preset.measured.fy_hz],
        }
        panels.append({"title": f"{name}: Q = {preset.config.q:g}", "freq_hz": f, "curves": curves})
    preset = get_preset("fig15")
    curves, peaks, gains = [], [], []
    for sensor, col in (("SP2", "fx_hz"), ("SP3", "fy_hz")):
        h = channel_lvl_response(preset.config, f, sensor=sensor)

        def sp_response(ff: np.ndarray, s: str = sensor) -> np.ndarray:
            return channel_lvl_response(preset.config, ff, sensor=s)

        pk = refined_peak(f, np.abs(h), lambda ff, r=sp_response: np.abs(r(ff)))
        phases.append(_peak_phase_deg(sp_response, pk))
        measured = getattr(preset.measured, col)  # on the SP axes (Table 1 *)
        peaks.append(pk)
        gains.append(float(np.abs(h).max()))
        curves.append(
            {
                "label": f"{sensor} / ground along its axis",
                "values": h,
                "measured_hz": measured,
                "peak_hz": pk,
            }
        )
        rows.append(["fig15", sensor, measured, pk, percent(pk, measured), gains[-1]])
        sec.compare(
            f"fig15 peak of {sensor}",
            table1_value(preset.measured.number, col),
            pk,
            lambda s=sensor, p=pk, m=measured: (
                f"The gain of {s} peaks at {p:.2f} Hz, {p - m:+.2f} Hz from the measured {m:g} "
                "Hz on the SP axes. "
                + fit_gap_reason(ctx, preset_gap(ctx, "fig15"), f"'{sec.title}', fig15 peak of {s}")
            ),
        )
    results["fig15"] = {
        "peak_hz": peaks,
        "peak_gain": gains,
        "measured_hz": [preset.measured.fx_hz, preset.measured.fy_hz],
    }
    results["phase_at_peak_deg"] = phases
    panels.append(
        {"title": f"fig15: SP2, SP3, Q = {preset.config.q:g}", "freq_hz": f, "curves": curves}
    )
    sec.results["transfer_functions"] = results
    lo, hi = TRANSFER_BAND_HZ
    sec.text(
        "Gain and phase of the platform's X and Y motion for ground motion along X and Y "
        "(Figs. 13, 14; the test sensor stood at the platform centre), and of the horizontal "
        "SPs (SP2, SP3) for ground motion along their axes (Fig. 15), with the published ground "
        "fits and Q. The measured curves are not available as numbers, so the comparison is of "
        "the peak frequencies with Table 1 (dotted lines in the figure; `seislvl tf --plot FILE "
        f"--measured CSV` overlays a measured curve). Grid: {f.size} frequencies over "
        f"{lo:g}-{hi:g} Hz, each peak refined between its neighbouring grid points to "
        f"{PEAK_XTOL_HZ:g} Hz. The phase at the peaks is {min(phases):.1f} to "
        f"{max(phases):.1f} deg (the hysteretic Q of Eq. 14)."
    )
    sec.table(
        [
            "preset",
            "direction",
            "measured peak [Hz]",
            "model peak [Hz]",
            "diff %",
            "model peak gain",
        ],
        rows,
    )
    sec.figure(
        "fig13_15_transfer.png",
        "Figs. 13-15 analogues: gain (top) and phase "
        "(bottom); dotted: measured peaks (Table 1), dots: model peaks",
        transfer_figure,
        panels,
    )
    return sec


def _xyz(v: Any) -> str:
    return ", ".join(f"{x:.3g}" if abs(x) > 1e-12 else f"{0:g}" for x in v)


def _singular_text(name: str, sing: list[SingularFrequency]) -> str:
    """Where and why the matrix of one layout is singular, in words."""
    if not sing:
        return f"{name}: T is not singular at any frequency."
    parts = []
    for d in sing:
        ratios = np.array(d.gravity_over_inertial_s2)
        if d.column_vanishes:
            vanish = (
                "Their ratio is the same in every row that senses it, so the whole column "
                f"vanishes at omega^2 = {d.omega2_s2:.0f} s^-2, i.e. f = {d.freq_hz:.2f} Hz."
            )
        else:
            vanish = (
                f"Their ratio differs a little between those rows ({ratios.min():.0f} to "
                f"{ratios.max():.0f} s^-2: the sensors' dips and arms differ), so what vanishes "
                f"at {d.freq_hz:.2f} Hz is this motion mixed with a little of the others."
            )
        geometry = "; ".join(
            f"{s} at r = ({_xyz(r)}) m, n = ({_xyz(n)})"
            for s, r, n in zip(d.sensors_blind, d.blind_positions_m, d.blind_axes, strict=True)
        )
        parts.append(
            f"{name}: T is singular at {d.freq_hz:.2f} Hz, where {d.null_motion} "
            f"({100 * d.null_share:.0f} % of the null vector) produces no output. "
            f"{', '.join(d.sensors_blind) or 'No sensor'} do not sense it at all (r x n, "
            f"position times sensing axis, has no component about that axis: {geometry}). "
            f"{', '.join(d.sensors_seeing)} sense it twice, with opposite signs: through the "
            "inertial term (lever arm and pendulum inertia, Eq. 31), constant, and through the "
            "gravity-tilt term g (arm . up) theta of Eq. 31, which for a rotation "
            f"{formula('theta = -alpha / omega^2')} falls as {formula('1/omega^2')}. " + vanish
        )
    return " ".join(parts)


def transfer_matrix_section(ctx: Context) -> SectionResult:
    """Eq. 22: condition number of the transfer matrix, and where and why it is singular."""
    layouts = {"default layout": default_layout()}
    f = np.geomspace(1.0, 100.0, 200)
    t = transfer_matrix(layouts["default layout"], f)
    sec = SectionResult(
        "transfer-matrix", f"Eq. 22: the {t.shape[0]} x {t.shape[1]} transfer matrix"
    )
    path, use = ctx.real_file("vbb_inventory", "Eq. 22: InSight VBB orientations")
    sec.real_data.append(use)
    if path is not None:
        import obspy

        layouts["InSight VBB orientations"] = layout_from_inventory(obspy.read_inventory(str(path)))
    rows, results, conds, sing_hz, notes, vbb = [], {}, {}, {}, [], {}
    for name, lay in layouts.items():
        t = transfer_matrix(lay, f)
        cond = condition_number(t)
        sing = singular_frequencies(lay)
        conds[name] = cond
        sing_hz[name] = [d.freq_hz for d in sing]
        vbb[name] = float(np.linalg.cond(t[:3, :3, -1]))
        results[name] = {
            "freq_hz": f,
            "condition_number": cond,
            "vbb_translation_cond": vbb[name],
            "singular": [d.to_dict() for d in sing],
        }
        rows.append(
            [
                name,
                *(float(np.interp(x, f, cond)) for x in COND_AT_HZ),
                vbb[name],
                ", ".join(f"{x:.2f}" for x in sing_hz[name]) or "none",
            ]
        )
        notes.append(_singular_text(name, sing))
    sec.results["transfer_matrix"] = results
    arms = [float(np.linalg.norm(s.position_m)) for s in layouts["default layout"].sensors]
    sec.text(
        "Condition number of T (six outputs against LVL acceleration and angular "
        f"acceleration, m/s^2 and rad/s^2) from {f[0]:g} to {f[-1]:g} Hz with the VBB "
        "rotation sensitivity of Eq. 31. Below a few Hz the VBB gravity-tilt term makes "
        "rotation easier to see; above it the rotation columns are small (the sensors sit "
        f"{100 * min(arms):.1f} to {100 * max(arms):.1f} cm from the centre of gravity in the "
        "default layout), which is why rotation is the hard part (Sect. 5.2). The VBB "
        "translation block alone has condition number "
        + ", ".join(f"{v:.3g} ({k})" for k, v in vbb.items())
        + f" at {f[-1]:g} Hz."
    )
    sec.text("The spike of the condition number: " + " ".join(notes))
    sec.table(
        [
            "layout",
            *(f"cond at {x:g} Hz" for x in COND_AT_HZ),
            "cond of VBB translation block",
            "T singular at [Hz]",
        ],
        rows,
    )
    sec.figure(
        "eq22_condition.png",
        "Condition number of the transfer matrix (dotted: the frequencies where it is singular)",
        condition_figure,
        f,
        conds,
        sing_hz,
    )
    return sec


def decimation_section(ctx: Context) -> SectionResult:
    """Sect. 6: an LVL resonance above 50 Hz through the SEIS FIR decimation, or aliased."""
    sec = SectionResult("decimation", "Sect. 6: data filtering")
    path, use = ctx.real_file("sp_resp", "Sect. 6: data filtering")
    sec.real_data.append(use)
    if path is None:
        sec.text("Skipped: " + use.detail + ".")
        return sec
    import obspy

    response = read_channel_response(path).response
    stages = fir_stages(response)
    fs = stages[0][2]  # the first FIR stage's input rate
    config = replace(get_preset("fig13").config, kh_g=1.5e6, c_g=2e5, q=60.0)
    f_res = float(eigenmodes(config).horizontal_frequencies_hz[0])
    n = int(fs * DECIMATION_RECORD_S)
    noise = np.random.default_rng(0).normal(size=n)
    ground = obspy.Stream([obspy.Trace(noise, header={"sampling_rate": fs})])
    on_lvl = apply_lvl_response(ground, config, sensor="SP2")[0].data
    f5, p5 = scipy.signal.welch(on_lvl, fs, nperseg=4096)
    peaks, where, curves = {}, {}, []
    for antialias, colour, kind in ((True, "tab:blue", "FIR"), (False, "tab:red", "picked")):
        x, fs2 = decimate_like_seis(on_lvl, fs, response, antialias=antialias)
        label = f"{fs2:g} sps, FIR ({path.name})" if antialias else f"{fs2:g} sps, samples picked"
        fd, p = scipy.signal.welch(x, fs2, nperseg=1024)
        curves.append((label, colour, fd, p))
        band = (fd > PEAK_BAND_HZ[0]) & (fd < PEAK_BAND_HZ[1])
        peaks[kind] = float(p[band].max() / np.median(p[band]))
        where[kind] = float(fd[band][int(np.argmax(p[band]))])
    alias = _folded(f_res, fs2)
    sec.results["decimation"] = {
        "resonance_hz": f_res,
        "input_rate_hz": fs,
        "output_rate_hz": fs2,
        "alias_hz": alias,
        "peak_to_median_5_45hz": {c[0]: peaks[k] for c, k in zip(curves, peaks, strict=True)},
        "peak_frequency_5_45hz": {c[0]: where[k] for c, k in zip(curves, where, strict=True)},
    }
    fir, picked, alias_found = peaks["FIR"], peaks["picked"], where["picked"]
    taps = " and ".join(str(t.size) for t, _, _ in stages)
    factor = round(fs / fs2)
    pv_in, pv_out = paper_value("sect6.input_rate_hz"), paper_value("sect6.output_rate_hz")
    sec.text(
        f"A stiff-ground variant of fig13 puts the horizontal resonance at {f_res:.1f} Hz, "
        f"above the {fs2 / 2:g} Hz Nyquist of {fs2:g} sps data (the paper: from "
        f"{pv_in.printed} to {pv_out.printed} sps, Sect. 6). White ground noise through the "
        f"LVL at {fs:g} sps, decimated with the {taps}-tap FIR of {path.name}, loses the "
        f"resonance; keeping one sample in {factor} aliases it to {alias:.1f} Hz."
    )
    lo, hi = PEAK_BAND_HZ
    sec.table(
        ["decimation", f"PSD peak / median, {lo:g}-{hi:g} Hz", "at [Hz]"],
        [[c[0], peaks[k], where[k]] for c, k in zip(curves, peaks, strict=True)],
    )
    ok = {
        "filtered": fir < FIR_PEAK_MAX,
        "aliased": picked > ALIAS_PEAK_MIN,
        "placed": abs(alias_found - alias) < ALIAS_TOL_HZ,
    }

    def why() -> str:
        parts = []
        if not ok["filtered"]:
            parts.append(
                f"with the FIR the largest PSD value in {lo:g}-{hi:g} Hz is {fir:.1f} times "
                f"the median (a peak above {FIR_PEAK_MAX:g}), at {where['FIR']:.1f} Hz"
            )
        if not ok["aliased"]:
            parts.append(
                f"without the FIR the peak is only {picked:.1f} times the median (at least "
                f"{ALIAS_PEAK_MIN:g} expected)"
            )
        if not ok["placed"]:
            parts.append(
                f"the peak without the FIR is at {alias_found:.2f} Hz, "
                f"{alias_found - alias:+.2f} Hz from the {alias:.2f} Hz where {f_res:.2f} Hz "
                f"folds at {fs2:g} sps"
            )
        return "; ".join(parts)

    sec.check(
        statement("sect6.decimation"),
        all(ok.values()),
        f"peak/median {fir:.1f} with the FIR (no peak), {picked:.0f} without it, at "
        f"{alias_found:.1f} Hz (alias expected at {alias:.1f} Hz)",
        why,
    )
    sec.figure(
        "sect6_decimation.png",
        "Resonance above Nyquist: filtered or aliased",
        decimation_figure,
        f5,
        p5,
        curves,
    )
    return sec
