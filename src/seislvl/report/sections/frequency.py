"""Report sections on frequency responses and the instrument: the transfer functions of
Figs. 13-15, the 6 x 6 transfer matrix of Eq. 22 and the SEIS decimation of Sect. 6.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np
import scipy.linalg
import scipy.signal

from seislvl.frequency import (
    condition_number,
    default_layout,
    frequency_response,
    layout_from_inventory,
    transfer_matrix,
    transfer_matrix_parts,
)
from seislvl.model import eigenmodes, get_preset
from seislvl.report.figures import condition_figure, decimation_figure, transfer_figure
from seislvl.report.published import statement, table1_value
from seislvl.report.results import Context, SectionResult, percent
from seislvl.report.sections.model import fig14_difference, fig14_explanation
from seislvl.response import (
    apply_lvl_response,
    channel_lvl_response,
    decimate_like_seis,
    read_channel_response,
)

__all__ = [
    "decimation_section",
    "refined_peak",
    "singular_frequencies",
    "transfer_matrix_section",
    "transfer_section",
]

#: The six motions of Eq. 22, in the order of the matrix's columns.
MOTIONS = (
    "acceleration along X",
    "acceleration along Y",
    "acceleration along Z",
    "angular acceleration about X",
    "angular acceleration about Y",
    "angular acceleration about Z",
)


def refined_peak(
    freq_hz: np.ndarray, gain: np.ndarray, evaluate: Callable[[np.ndarray], np.ndarray]
) -> float:
    """The gain maximum: the grid's, refined on a grid 20 times finer over its two
    neighbouring steps (``evaluate(f)`` gives the gain at frequencies ``f``)."""
    k = int(np.argmax(gain))
    lo, hi = freq_hz[max(k - 1, 0)], freq_hz[min(k + 1, freq_hz.size - 1)]
    fine = np.linspace(lo, hi, 41)
    return float(fine[int(np.argmax(evaluate(fine)))])


def transfer_section(ctx: Context) -> SectionResult:
    """Figs. 13-15: gain and phase of the fitted presets, the peaks against Table 1."""
    sec = SectionResult("transfer", "Figs. 13-15: transfer functions of the fitted presets")
    f = np.linspace(5.0, 100.0, ctx.settings.transfer_points)
    results: dict[str, Any] = {}
    rows, panels = [], []
    why14 = fig14_explanation(fig14_difference(ctx))
    for name, (row_number, outputs) in {
        "fig13": (1, ("platform x", "platform y")),
        "fig14": (5, ("platform x", "platform y")),
    }.items():
        preset = get_preset(name)
        tf = frequency_response(preset.config, f)
        inputs = ("ground x", "ground y")
        curves, peaks, gains = [], [], []
        for out, inp, col in zip(outputs, inputs, ("fx_hz", "fy_hz"), strict=True):
            h = tf.get(out, inp)

            def gain_at(
                ff: np.ndarray, o: str = out, i: str = inp, c: object = preset.config
            ) -> np.ndarray:
                return np.abs(frequency_response(c, ff).get(o, i))

            pk = refined_peak(f, np.abs(h), gain_at)
            measured = getattr(preset.measured, col)
            peaks.append(pk)
            gains.append(float(np.abs(h).max()))
            curves.append(
                {"label": f"{out} / {inp}", "values": h, "measured_hz": measured, "peak_hz": pk}
            )
            rows.append([name, out[-1], measured, pk, percent(pk, measured), gains[-1]])
            sec.compare(
                f"{name} peak of {out} / {inp}",
                table1_value(row_number, col),
                pk,
                why14 if name == "fig14" else "",
            )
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

        def sp_gain(ff: np.ndarray, s: str = sensor) -> np.ndarray:
            return np.abs(channel_lvl_response(preset.config, ff, sensor=s))

        pk = refined_peak(f, np.abs(h), sp_gain)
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
        sec.compare(f"fig15 peak of {sensor}", table1_value(6, col), pk)
    results["fig15"] = {
        "peak_hz": peaks,
        "peak_gain": gains,
        "measured_hz": [preset.measured.fx_hz, preset.measured.fy_hz],
    }
    panels.append(
        {"title": f"fig15: SP2, SP3, Q = {preset.config.q:g}", "freq_hz": f, "curves": curves}
    )
    sec.results["transfer_functions"] = results
    sec.text(
        "Gain and phase of the platform's X and Y motion for ground motion along X and Y "
        "(Figs. 13, 14; the test sensor stood at the platform centre), and of the horizontal "
        "SPs (SP2, SP3) for ground motion along their axes (Fig. 15), with the published ground "
        "fits and Q. The measured curves are not available as numbers, so the comparison is of "
        "the peak frequencies with Table 1 (dotted lines in the figure; `seislvl tf --plot FILE "
        f"--measured CSV` overlays a measured curve). Grid: {f.size} frequencies over 5-100 Hz, "
        "each peak refined to a twentieth of a grid step. The phase passes through -90 deg at "
        "each resonance, as the hysteretic Q of Eq. 14 makes it."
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


def singular_frequencies(layout: Any) -> list[dict[str, Any]]:
    """Frequencies where the Eq. 22 matrix ``T0 + T2 / omega^2`` is singular, and why.

    ``det(T0 + mu T2) = 0`` is a generalised eigenproblem in ``mu = 1 / omega^2``; each real
    positive ``mu`` is a singular frequency.  For each: the null motion (the column
    combination that no sensor sees), the sensors that do not sense it at all, and the
    ratio of the gravity and inertial terms in the others.
    """
    t0, t2 = transfer_matrix_parts(layout)
    if t0.shape[0] != 6 or not np.any(t2):
        return []
    mu = scipy.linalg.eigvals(t0, -t2)
    out = []
    for m in mu:
        if not (np.isfinite(m) and abs(m.imag) < 1e-9 * abs(m) and m.real > 0):
            continue
        w2 = 1.0 / m.real
        t = t0 + t2 / w2
        _, s, vh = np.linalg.svd(t)
        v = vh[-1] / np.abs(vh[-1]).max()
        k = int(np.argmax(np.abs(v)))
        dominant = float(np.abs(v[k]) ** 2 / np.sum(np.abs(v) ** 2))
        blind = [i for i in range(6) if abs(t0[i, k]) < 1e-12 and abs(t2[i, k]) < 1e-12]
        geometry = "; ".join(
            f"{layout.sensors[i].name} at r = ({_xyz(layout.sensors[i].position_m)}) m, "
            f"n = ({_xyz(layout.sensors[i].axis)})"
            for i in blind
        )
        ratios = [-t2[i, k] / t0[i, k] for i in range(6) if abs(t0[i, k]) > 1e-12]
        out.append(
            {
                "freq_hz": float(np.sqrt(w2) / (2 * np.pi)),
                "omega2_s2": float(w2),
                "null_motion": MOTIONS[k],
                "null_share": dominant,
                "sensors_blind": [layout.sensors[i].name for i in blind],
                "sensors_all": [sensor.name for sensor in layout.sensors],
                "blind_geometry": geometry,
                "gravity_over_inertial_s2": ratios,
                "smallest_singular_value": float(s[-1]),
            }
        )
    return sorted(out, key=lambda d: d["freq_hz"])


def _xyz(v: Any) -> str:
    return ", ".join(f"{x:.3g}" if abs(x) > 1e-12 else "0" for x in v)


def _singular_text(name: str, sing: list[dict[str, Any]]) -> str:
    """Where and why the matrix of one layout is singular, in words."""
    if not sing:
        return f"{name}: T is not singular at any frequency."
    parts = []
    for d in sing:
        ratios = np.array(d["gravity_over_inertial_s2"])
        seen = [s for s in d["sensors_all"] if s not in d["sensors_blind"]]
        if ratios.size and np.allclose(ratios, ratios[0], rtol=1e-6):
            vanish = (
                "Their ratio is the same in every row that senses it, so the whole column "
                f"vanishes at omega^2 = {d['omega2_s2']:.0f} s^-2, i.e. f = {d['freq_hz']:.2f} Hz."
            )
        else:
            vanish = (
                f"Their ratio differs a little between those rows ({ratios.min():.0f}-"
                f"{ratios.max():.0f} s^-2: the sensors' dips and arms differ), so what vanishes "
                f"at {d['freq_hz']:.2f} Hz is this motion mixed with a little of the others."
            )
        parts.append(
            f"{name}: T is singular at {d['freq_hz']:.2f} Hz, where {d['null_motion']} "
            f"({100 * d['null_share']:.0f} % of the null vector) produces no output. "
            f"{', '.join(d['sensors_blind']) or 'No sensor'} do not sense it at all (r x n, "
            "position times sensing axis, has no component about that axis: "
            f"{d['blind_geometry']}). {', '.join(seen)} sense it twice, with opposite signs: "
            "through the inertial term (lever arm and pendulum inertia, Eq. 31), constant, and "
            "through the gravity-tilt term g (arm . up) theta of Eq. 31, which for a rotation "
            "theta = -alpha / omega^2 falls as 1/omega^2. " + vanish
        )
    return " ".join(parts)


def transfer_matrix_section(ctx: Context) -> SectionResult:
    """Eq. 22: condition number of the 6 x 6 transfer matrix, and where and why it is singular."""
    sec = SectionResult("transfer-matrix", "Eq. 22: the 6 x 6 transfer matrix")
    f = np.geomspace(1.0, 100.0, 200)
    layouts = {"default layout": default_layout()}
    path, use = ctx.real_file("vbb_inventory", "Eq. 22: InSight VBB orientations")
    sec.real_data.append(use)
    if path is not None:
        import obspy

        layouts["InSight VBB orientations"] = layout_from_inventory(obspy.read_inventory(str(path)))
    rows, results, conds, sing_hz, notes = [], {}, {}, {}, []
    for name, lay in layouts.items():
        t = transfer_matrix(lay, f)
        cond = condition_number(t)
        sing = singular_frequencies(lay)
        conds[name] = cond
        sing_hz[name] = [d["freq_hz"] for d in sing]
        vbb = float(np.linalg.cond(t[:3, :3, -1]))
        results[name] = {
            "freq_hz": f,
            "condition_number": cond,
            "vbb_translation_cond": vbb,
            "singular": sing,
        }
        rows.append(
            [
                name,
                float(np.interp(10.0, f, cond)),
                float(np.interp(40.0, f, cond)),
                vbb,
                ", ".join(f"{x:.2f}" for x in sing_hz[name]) or "none",
            ]
        )
        notes.append(_singular_text(name, sing))
    sec.results["transfer_matrix"] = results
    sec.text(
        "Condition number of T (six outputs against LVL acceleration and angular "
        "acceleration, m/s^2 and rad/s^2) with the VBB rotation sensitivity of Eq. 31. Below "
        "a few Hz the VBB gravity-tilt term makes rotation easier to see; above it the "
        "rotation columns are small (lever arms of 6-12 cm), which is why rotation is the "
        "hard part (Sect. 5.2). The VBB translation block alone is well conditioned."
    )
    sec.text("The spike of the condition number: " + " ".join(notes))
    sec.table(
        [
            "layout",
            "cond at 10 Hz",
            "cond at 40 Hz",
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
    config = replace(get_preset("fig13").config, kh_g=1.5e6, c_g=2e5, q=60.0)
    f_res = float(eigenmodes(config).horizontal_frequencies_hz[0])
    fs, n = 500.0, 500 * 120
    noise = np.random.default_rng(0).normal(size=n)
    ground = obspy.Stream([obspy.Trace(noise, header={"sampling_rate": fs})])
    on_lvl = apply_lvl_response(ground, config, sensor="SP2")[0].data
    f5, p5 = scipy.signal.welch(on_lvl, fs, nperseg=4096)
    peaks, where, curves = {}, {}, []
    for antialias, colour, label in (
        (True, "tab:blue", "100 sps, FIR (EHU RESP)"),
        (False, "tab:red", "100 sps, samples picked"),
    ):
        x, fs2 = decimate_like_seis(on_lvl, fs, response, antialias=antialias)
        fd, p = scipy.signal.welch(x, fs2, nperseg=1024)
        curves.append((label, colour, fd, p))
        band = (fd > 5) & (fd < 45)
        peaks[label] = float(p[band].max() / np.median(p[band]))
        where[label] = float(fd[band][int(np.argmax(p[band]))])
    sec.results["decimation"] = {
        "resonance_hz": f_res,
        "alias_hz": 100 - f_res,
        "peak_to_median_5_45hz": peaks,
        "peak_frequency_5_45hz": where,
    }
    fir, picked = peaks["100 sps, FIR (EHU RESP)"], peaks["100 sps, samples picked"]
    alias_found = where["100 sps, samples picked"]
    sec.text(
        f"A stiff-ground variant of fig13 puts the horizontal resonance at {f_res:.1f} Hz, "
        "above the 50 Hz Nyquist of 100 sps data. White ground noise through the LVL at 500 sps, "
        "decimated with the 241-tap FIR of RESP.XB.ELYSE.65.EHU, loses the resonance; picking "
        f"every fifth sample aliases it to {100 - f_res:.1f} Hz."
    )
    sec.table(
        ["decimation", "PSD peak / median, 5-45 Hz", "at [Hz]"],
        [[k, v, where[k]] for k, v in peaks.items()],
    )
    sec.check(
        statement("sect6.decimation"),
        fir < 10.0 and picked > 100.0 and abs(alias_found - (100 - f_res)) < 1.0,
        f"peak/median {fir:.1f} with the FIR (no peak), {picked:.0f} without it, at "
        f"{alias_found:.1f} Hz (alias expected at {100 - f_res:.1f} Hz)",
        "The FIR does not remove the resonance or the alias is not where expected.",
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
