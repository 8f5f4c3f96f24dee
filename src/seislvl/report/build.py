"""``seislvl reproduce``: regenerate the paper's model results as an HTML report.

Writes ``DIR/index.html``, ``DIR/results.json`` and the figures (PNG) beside them.  Every
model number is shown next to the paper's, with the difference.  Sections so far:

* Table 1: tilts from the leg lengths, and the horizontal resonances of the fitted
  configurations (Figs. 13-15) against the measured ones;
* the validation ladder of Fig. 10 with its analytic limits (Eqs. 15-16);
* the mode shapes of Fig. 11;
* the sensitivity studies of Figs. 12 and 16, and the check of the statement of Sect. 5.1
  that only two modes lie below 50 Hz (range of ``kv_g`` where it holds);
* the dependence of the results on the two quantities the paper does not give (``kv_g`` for
  the fitted presets and the height of the centre of gravity);
* the transfer-function gains of Figs. 13-15 and the 6 x 6 transfer matrix of Eq. 22;
* the SEIS decimation of Sect. 6 applied to an LVL resonance above 50 Hz;
* the Poulos & Davis numbers of Sect. 5.1.1, the Table 1 inversions and Fig. 21;
* a synthetic lab measurement: picks against the model and the Fig. 8 histogram of PSD
  against transfer-function picks over many windows;
* rotational seismology (Sect. 5.2): phase velocities (Fig. 23) and the calibration-error
  Monte Carlo of Table 3 (Figs. 24-26).
"""

from __future__ import annotations

import html
import json
import math
import sys
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import scipy.signal

from seislvl import __version__
from seislvl.data import DATA_ENV, INSIGHT_FILES, DataDir, find_data_dir
from seislvl.errors import DataError
from seislvl.frequency import (
    TransferFunction,
    condition_number,
    default_layout,
    frequency_response,
    layout_from_inventory,
    transfer_matrix,
)
from seislvl.ground import (
    Priors,
    chi2,
    horizontal_frequencies,
    monte_carlo,
    plate_stiffness,
    stiffness_ratio,
    youngs_modulus_from_p_modulus_relation,
    youngs_modulus_from_vs,
)
from seislvl.io_safe import check_output_dir, replace_dir
from seislvl.model import (
    eigenmodes,
    ground_tilt,
    ladder_base,
    mode_count_range,
    sweep,
    validation_ladder,
)
from seislvl.model.presets import (
    KV_G_HARD_FLOOR_N_M,
    KV_G_REGOLITH_N_M,
    PRESETS,
    TABLE1,
    get_preset,
)
from seislvl.plotting import (
    plot_calibration_spectra,
    plot_calibration_traces,
    plot_condition_number,
    plot_ladder,
    plot_layout_sensitivity,
    plot_mode_shape,
    plot_modes,
    plot_phase_velocity_histograms,
    plot_relative_transfer,
    plot_rotation_fit,
    plot_sweep,
    plot_trade_off,
    plot_transfer_gain,
)
from seislvl.records import (
    pick_from_psd,
    pick_from_transfer,
    relative_transfer,
    synthetic_lab_record,
    track_resonances,
)
from seislvl.response import (
    apply_lvl_response,
    channel_lvl_response,
    decimate_like_seis,
    read_channel_response,
)

__all__ = ["Report", "reproduce"]

# Table 1 row -> the preset carrying the paper's fit of it (Figs. 13-15)
_FITTED = {PRESETS[n].measured.number: n for n in ("fig13", "fig14", "fig15")}


@dataclass
class Report:
    """What :func:`reproduce` wrote.

    Attributes
    ----------
    out_dir
        Output folder.
    results
        The content of ``results.json``.
    figures
        Names of the figure files written.
    real_data
        One entry per section that can use the real InSight files: ``section``, ``file``,
        ``ran`` (on the real file) and ``detail`` (where it was found, or why not).
    """

    out_dir: Path
    results: dict[str, Any] = field(default_factory=dict)
    figures: list[str] = field(default_factory=list)
    real_data: list[dict[str, Any]] = field(default_factory=list)
    _html: list[str] = field(default_factory=list, repr=False)

    @property
    def index_html(self) -> Path:
        return self.out_dir / "index.html"

    def section(self, title: str, text: str) -> None:
        self._html.append(f"<h2>{html.escape(title)}</h2>\n<p>{text}</p>")

    def table(self, header: list[str], rows: list[list[Any]]) -> None:
        def cell(x: Any) -> str:
            if isinstance(x, float):
                return "" if math.isnan(x) else f"{x:.4g}"
            return html.escape(str(x))

        head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
        body = "".join("<tr>" + "".join(f"<td>{cell(c)}</td>" for c in r) + "</tr>" for r in rows)
        self._html.append(f"<table><tr>{head}</tr>{body}</table>")

    def figure(self, fig: plt.Figure, name: str, caption: str) -> None:
        fig.savefig(self.out_dir / name, dpi=110)
        plt.close(fig)
        self.figures.append(name)
        self._html.append(
            f'<figure><img src="{name}" alt="{html.escape(caption)}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>"
        )

    def write(self) -> None:
        style = (
            "body{font-family:sans-serif;max-width:1100px;margin:auto}"
            "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #bbb;"
            "padding:3px 7px;font-size:90%}img{max-width:100%}"
        )
        page = (
            f"<!doctype html><html><head><meta charset='utf-8'><title>seislvl report</title>"
            f"<style>{style}</style></head><body><h1>seislvl {__version__}: reproduction of "
            "Fayon et al. (2018)</h1>" + "\n".join(self._html) + "</body></html>"
        )
        self.index_html.write_text(page, encoding="utf-8")
        (self.out_dir / "results.json").write_text(
            json.dumps(self.results, indent=1, allow_nan=False, default=_json_default),
            encoding="utf-8",
        )


def _json_default(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    raise TypeError(type(obj))


def _pct(model: float, paper: float) -> float:
    return 100.0 * (model - paper) / paper


def _table1(rep: Report) -> None:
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
        name = _FITTED.get(row.number, f"table1-{row.number}")
        modes = eigenmodes(get_preset(name).config)
        f1, f2 = modes.horizontal_frequencies_hz
        measured = sorted((row.fx_hz, row.fy_hz))
        rows_f.append(
            [
                row.number,
                name,
                measured[0],
                f1,
                _pct(f1, measured[0]),
                measured[1],
                f2,
                _pct(f2, measured[1]),
                modes.count_below(50.0),
            ]
        )
        results.append(
            {
                "row": row.number,
                "preset": name,
                "fitted_in_paper": row.number in _FITTED,
                "tilt_x_deg": {"paper": row.tilt_x_deg, "model": tilt.tilt_x_deg},
                "tilt_y_deg": {"paper": row.tilt_y_deg, "model": tilt.tilt_y_deg},
                "measured_hz": measured,
                "model_hz": [f1, f2],
                "modes_below_50hz": modes.count_below(50.0),
            }
        )
    rep.results["table1"] = results
    rep.section(
        "Table 1: tilts and horizontal resonances",
        "Tilts follow from the leg lengths with leg axes on a 0.125 m circle. Frequencies: "
        "rows 1, 5, 6 use the ground parameters the paper fitted (Figs. 13-15); rows 2-4 have "
        "no published fit and carry the generic ground set of Fig. 12, so their differences "
        "only show how far that set is from each measurement. Pairs are sorted (low, high); "
        "row 6 was measured on the SP axes.",
    )
    rep.table(
        ["row", "surface", "tilt X paper", "tilt X model", "tilt Y paper", "tilt Y model"],
        rows_tilt,
    )
    rep.table(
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


def _ladder(rep: Report) -> None:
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
                s.paper_hz if s.paper_hz else "",
                s.analytic_hz if s.analytic_hz else "",
                s.vertical_mode_hz if s.vertical_mode_hz else "",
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
    rep.results["ladder"] = results
    light = validation_ladder(base=replace(ladder_base(), leg_masses_kg=(1e-6,) * 3))
    c_model, c_light = steps[2].vertical_mode_hz, light[2].vertical_mode_hz
    rep.results["ladder_step_c_massless_legs_hz"] = c_light
    rep.section(
        "Fig. 10: validation ladder",
        "5.3 kg, legs at half stroke. Rigid links are eliminated, so each step has as many "
        "modes as free DOF. Eq. 16 assumes massless legs; the model's vertical mode in step (c) "
        f"includes the legs' mass and is {_pct(c_model, 104.9):+.2f} % from 104.9 Hz; with "
        f"1 mg legs it is {c_light:.2f} Hz.",
    )
    rep.table(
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
    rep.figure(plot_ladder(steps), "fig10_ladder.png", "Fig. 10 analogue: all modes per step")


def _fig11(rep: Report) -> None:
    config = get_preset("fig13").config
    modes = eigenmodes(config)
    rep.results["fig11"] = {"preset": "fig13", **modes.to_dict()}
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.3), layout="constrained")
    plot_modes(modes, ax=axes[0], title="fig13 preset: all 21 modes")
    i, j = modes.horizontal_pair()
    plot_mode_shape(config, modes, i, ax=axes[1])
    plot_mode_shape(config, modes, j, ax=axes[2])
    rep.section(
        "Fig. 11: the 21 modes and the two horizontal platform modes",
        f"Preset fig13. Horizontal modes: {modes.frequencies_hz[i]:.2f} Hz and "
        f"{modes.frequencies_hz[j]:.2f} Hz (azimuths {modes.direction_deg[i]:.0f} and "
        f"{modes.direction_deg[j]:.0f} deg; the off-diagonal term of Table 2's inertia sets "
        "the axes of the nearly degenerate pair).",
    )
    rep.table(
        ["mode", "f [Hz]", "label", "platform share"],
        [
            [k + 1, f, lab, s]
            for k, (f, lab, s) in enumerate(
                zip(modes.frequencies_hz, modes.labels, modes.platform_share, strict=True)
            )
        ],
    )
    rep.figure(fig, "fig11_modes.png", "Fig. 11 analogue")


def _sweeps(rep: Report, n: int) -> None:
    base = get_preset("fig12").config
    results: dict[str, Any] = {}
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), layout="constrained")
    rows = []
    for ax, param in zip(axes, ("mass", "leg-length"), strict=True):
        s = sweep(base, param, n=n)
        results[param] = s.to_dict()
        plot_sweep(s, ax=ax)
        d = np.diff(s.horizontal_hz, axis=0)
        rows.append(
            [
                param,
                "decrease",
                bool(np.all(d < 0)),
                s.horizontal_hz[0].min(),
                s.horizontal_hz[-1].min(),
            ]
        )
    rep.results["fig12"] = results
    rep.section(
        "Fig. 12: frequency against mass and leg length",
        "Fig. 12 parameter set (kv_g = 1e6 N/m, kh_g = 3e5 N/m, C_g = 5.73e3 N m/rad). Mass "
        "changes scale the inertia with it; leg masses and kh_p follow the length laws. The "
        "paper states that both horizontal frequencies decrease when either grows.",
    )
    rep.table(
        ["parameter", "paper's trend", "model monotone", "f at start [Hz]", "f at end [Hz]"], rows
    )
    rep.figure(fig, "fig12_sweeps.png", "Fig. 12 analogue (grey: other modes below 100 Hz)")

    results16: dict[str, Any] = {}
    fig, axes = plt.subplots(1, 3, figsize=(14, 4), layout="constrained")
    rows = []
    for ax, param in zip(axes, ("kh_g", "kv_g", "c_g"), strict=True):
        s = sweep(base, param, n=n)
        results16[param] = s.to_dict()
        plot_sweep(s, ax=ax)
        h = s.horizontal_hz
        rows.append(
            [
                param,
                float(h.min()),
                float(h.max()),
                100 * float(h.max() - h.min()) / float(h.min()),
                int(s.branch_switch.sum()),
                100 * float(np.max(h[:, 1] / h[:, 0] - 1)),
            ]
        )
    rep.results["fig16"] = results16
    kv_spread = rows[1][3]
    rep.section(
        "Fig. 16: sensitivity to the ground parameters",
        "Same base set. The paper: kh_g and C_g raise the horizontal frequencies considerably, "
        f"kv_g over six decades does not change them. The model agrees: kv_g moves the pair by "
        f"{kv_spread:.2f} % over the sweep, with the centre of gravity in the attachment plane "
        "(the default, see 'Centre-of-gravity height' below). Each curve is one branch: the "
        "pair is named at every value by the package's rule (most horizontal mode and its "
        "partner in the perpendicular coupled system) and neighbouring values are checked to "
        "be the same pair of mode shapes (MAC); 'branch switches' counts the steps where they "
        "are not (drawn as gaps).",
    )
    rep.results["fig16_kv_g_spread_percent"] = kv_spread
    rep.table(
        ["parameter", "min f [Hz]", "max f [Hz]", "range %", "branch switches", "max split %"],
        rows,
    )
    rep.figure(fig, "fig16_sensitivity.png", "Fig. 16 analogue")


def _assumptions(rep: Report, n: int) -> None:
    rows, results = [], {}
    for name in ("fig13", "fig14", "fig15", "fig12", "mars-nominal"):
        r = mode_count_range(get_preset(name).config, "kv_g", n=max(n, 21))
        results[name] = {"lower_n_m": r.lower, "upper_n_m": r.upper}
        rows.append([name, "never" if r.lower is None else f"{r.lower:.3g} to {r.upper:.3g}"])
    rep.results["two_modes_below_50hz_kv_g_range"] = results
    rep.section(
        "Sect. 5.1: 'only two modes below 50 Hz'",
        "Range of kv_g (N/m, searched 1e4-1e12) where exactly two modes lie below 50 Hz. "
        "Where it never holds, the yaw mode (or the rocking modes) is below 50 Hz too.",
    )
    rep.table(["preset", "kv_g range"], rows)

    _cg_height(rep)
    _kh_p(rep)


def _cg_height(rep: Report) -> None:
    """Every Table 1 row's pair against the CoG height and kv_g (issue of the default)."""
    heights = [0.0, 0.01, 0.03]
    kv_values = [5.5e5, 1e6, 1e7]
    dep: dict[str, Any] = {}
    rows = []
    for row in TABLE1:
        name = _FITTED.get(row.number, f"table1-{row.number}")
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
    rep.results["cg_height_dependence"] = dep
    rep.section(
        "Centre-of-gravity height and kv_g: what every Table 1 row depends on",
        "The paper gives neither the height of the assembly's centre of gravity above the "
        "legs' attachment plane nor kv_g for the lab rows. The height couples horizontal "
        "translation to rocking, and only through it does kv_g reach the horizontal modes. "
        "The default height is 0 (the paper's statements that kv_g has no effect over six "
        "decades and 'can be selected arbitrarily' hold only there, and Eq. 3 writes the "
        "springs relative to the platform's centre of mass with no offset); the default kv_g "
        "is the paper's 1e6 N/m on hard floors and 5.5e5 N/m (Fig. 20) on sand. Columns: "
        "f1/f2 [Hz] for kv_g = 5.5e5, 1e6 and 1e7 N/m; last column: spread of f1 over kv_g.",
    )
    rep.table(
        ["row", "preset", "CoG height [m]", "5.5e5 N/m", "1e6 N/m", "1e7 N/m", "kv_g spread %"],
        rows,
    )


def _kh_p(rep: Report) -> None:
    """The paper: kh_p 'can be selected arbitrarily'.  It cannot in this model."""
    config = get_preset("fig13").config
    values = [4e5, 7.9e5, 12.5e5, math.inf]
    f = [
        eigenmodes(replace(config, kh_p=(v,) * 3)).horizontal_frequencies_hz.tolist()
        for v in values
    ]
    rep.results["kh_p_dependence"] = {
        "preset": "fig13",
        "kh_p_n_m": [None if math.isinf(v) else v for v in values],
        "horizontal_hz": f,
    }
    rep.section(
        "Sect. 4.1: 'k_h^p can be selected arbitrarily' - not in this model",
        "Each leg is three compliances in series, 1/k = 1/kh_p + 1/kh_g + L^2/C_g, so kh_p "
        "matters as much as kh_g does (this series law is also where the Eq. 19 trade-off "
        "comes from). Fig. 13 fit with kh_p fixed over Table 2's range and rigid; the default "
        "follows the leg length (Table 2 range, linear law).",
    )
    rep.table(
        ["kh_p [N/m]", "f1 [Hz]", "f2 [Hz]"],
        [["rigid" if math.isinf(v) else v, *x] for v, x in zip(values, f, strict=True)],
    )


def _transfer_figures(rep: Report, n: int) -> None:
    f = np.linspace(5.0, 100.0, 40 * n)
    results: dict[str, Any] = {}
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5), layout="constrained")
    rows = []
    for ax, name in zip(axes[:2], ("fig13", "fig14"), strict=True):
        preset = get_preset(name)
        tf = frequency_response(preset.config, f)
        pairs = [("platform x", "ground x"), ("platform y", "ground y")]
        plot_transfer_gain(
            tf,
            pairs,
            ax=ax,
            offset_decades=1.0,
            title=f"{name}: Q = {preset.config.q:g} (y curve offset)",
        )
        peaks = [float(f[np.argmax(np.abs(tf.get(o, i)))]) for o, i in pairs]
        gains = [float(np.abs(tf.get(o, i)).max()) for o, i in pairs]
        row = preset.measured
        results[name] = {
            "peak_hz": peaks,
            "peak_gain": gains,
            "measured_hz": [row.fx_hz, row.fy_hz],
        }
        rows += [
            [name, d, m, p, _pct(p, m), g]
            for d, m, p, g in zip("xy", (row.fx_hz, row.fy_hz), peaks, gains, strict=True)
        ]
    preset = get_preset("fig15")
    sp = {k: channel_lvl_response(preset.config, f, sensor=k) for k in ("SP2", "SP3")}
    tf = TransferFunction(
        f, np.array([[sp["SP2"]], [sp["SP3"]]]), ("SP2", "SP3"), ("ground along axis",)
    )
    plot_transfer_gain(
        tf,
        [("SP2", "ground along axis"), ("SP3", "ground along axis")],
        ax=axes[2],
        offset_decades=1.0,
        title="fig15: SP2, SP3 (Q = 40)",
    )
    peaks = [float(f[np.argmax(np.abs(sp[k]))]) for k in ("SP2", "SP3")]
    measured = (preset.measured.fx_hz, preset.measured.fy_hz)  # on the SP axes (Table 1 *)
    results["fig15"] = {"peak_hz": peaks, "measured_hz": list(measured)}
    rows += [
        ["fig15", k, m, p, _pct(p, m), float(np.abs(sp[k]).max())]
        for k, m, p in zip(("SP2", "SP3"), measured, peaks, strict=True)
    ]
    rep.results["transfer_functions"] = results
    rep.section(
        "Figs. 13-15: transfer-function gains",
        "Gain of the platform's X and Y motion for ground motion along X and Y (Figs. 13, 14; "
        "the test sensor stood at the platform centre), and of the horizontal SPs (SP2, SP3) "
        "for ground motion along their axes (Fig. 15), with the published ground fits and Q. "
        "The measured curves are not available as numbers, so the comparison is of the peak "
        "frequencies with Table 1; `seislvl tf --plot FILE --measured CSV` overlays a measured "
        "curve.",
    )
    rep.table(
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
    rep.figure(fig, "fig13_15_transfer.png", "Figs. 13-15 analogues")


def _real_file(rep: Report, data: DataDir | None, role: str, section: str) -> Path | None:
    """The InSight file for ``section``, recording in the report whether it ran on it."""
    name = INSIGHT_FILES[role]
    path = data.file(name) if data is not None else None
    if path is None:
        reason = (
            f"{name} is not in {data.path} (from {data.source})"
            if data is not None
            else f"no data folder (give --data DIR or set {DATA_ENV})"
        )
    else:
        reason = f"{path} (from {data.source})"  # type: ignore[union-attr]
    rep.real_data.append({"section": section, "file": name, "ran": path is not None,
                          "detail": reason})  # fmt: skip
    return path


def _transfer_matrix(rep: Report, data: DataDir | None) -> None:
    f = np.geomspace(1.0, 100.0, 200)
    layouts = {"default layout": default_layout()}
    inv_path = _real_file(rep, data, "vbb_inventory", "Eq. 22: InSight VBB orientations")
    if inv_path is not None:
        import obspy

        layouts["InSight VBB orientations"] = layout_from_inventory(
            obspy.read_inventory(str(inv_path))
        )
    fig, ax = plt.subplots(figsize=(6, 4), layout="constrained")
    rows, results = [], {}
    for name, lay in layouts.items():
        t = transfer_matrix(lay, f)
        cond = condition_number(t)
        plot_condition_number(f, cond, ax=ax, label=name)
        vbb = float(np.linalg.cond(t[:3, :3, -1]))
        results[name] = {"freq_hz": f, "condition_number": cond, "vbb_translation_cond": vbb}
        rows.append([name, float(np.interp(10.0, f, cond)), float(np.interp(40.0, f, cond)), vbb])
    rep.results["transfer_matrix"] = results
    rep.section(
        "Eq. 22: the 6 x 6 transfer matrix",
        "Condition number of T (six outputs against LVL acceleration and angular "
        "acceleration, m/s^2 and rad/s^2) with the VBB rotation sensitivity of Eq. 31. Below "
        "a few Hz the VBB gravity-tilt term makes rotation easier to see; above it the "
        "rotation columns are small (lever arms of 6-12 cm), which is why rotation is the "
        "hard part (Sect. 5.2). The VBB translation block alone is well conditioned.",
    )
    rep.table(["layout", "cond at 10 Hz", "cond at 40 Hz", "cond of VBB translation block"], rows)
    rep.figure(fig, "eq22_condition.png", "Condition number of the transfer matrix")


def _decimation(rep: Report, data: DataDir | None) -> None:
    resp_path = _real_file(rep, data, "sp_resp", "Sect. 6: data filtering")
    if resp_path is None:
        rep.section(
            "Sect. 6: data filtering",
            "Skipped: " + html.escape(rep.real_data[-1]["detail"]) + ".",
        )
        return
    import obspy
    import scipy.signal

    response = read_channel_response(resp_path).response
    config = replace(get_preset("fig13").config, kh_g=1.5e6, c_g=2e5, q=60.0)
    f_res = float(eigenmodes(config).horizontal_frequencies_hz[0])
    fs, n = 500.0, 500 * 120
    noise = np.random.default_rng(0).normal(size=n)
    ground = obspy.Stream([obspy.Trace(noise, header={"sampling_rate": fs})])
    on_lvl = apply_lvl_response(ground, config, sensor="SP2")[0].data
    fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
    f5, p5 = scipy.signal.welch(on_lvl, fs, nperseg=4096)
    ax.semilogy(f5, p5, color="0.6", label="500 sps on the LVL")
    peaks = {}
    for antialias, colour, label in (
        (True, "tab:blue", "100 sps, FIR (EHU RESP)"),
        (False, "tab:red", "100 sps, samples picked"),
    ):
        x, fs2 = decimate_like_seis(on_lvl, fs, response, antialias=antialias)
        f, p = scipy.signal.welch(x, fs2, nperseg=1024)
        ax.semilogy(f, p, color=colour, label=label)
        band = (f > 5) & (f < 45)
        peaks[label] = float(p[band].max() / np.median(p[band]))
    ax.axvline(50, color="k", lw=0.8)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("PSD")
    ax.legend(fontsize="small")
    rep.results["decimation"] = {
        "resonance_hz": f_res,
        "alias_hz": 100 - f_res,
        "peak_to_median_5_45hz": peaks,
    }
    rep.section(
        "Sect. 6: data filtering",
        f"A stiff-ground variant of fig13 puts the horizontal resonance at {f_res:.1f} Hz, "
        "above the 50 Hz Nyquist of 100 sps data. White ground noise through the LVL at 500 sps, "
        "decimated with the 241-tap FIR of RESP.XB.ELYSE.65.EHU, loses the resonance; picking "
        f"every fifth sample aliases it to {100 - f_res:.1f} Hz.",
    )
    rep.table(["decimation", "PSD peak / median, 5-45 Hz"], [[k, v] for k, v in peaks.items()])
    rep.figure(fig, "sect6_decimation.png", "Resonance above Nyquist: filtered or aliased")


def _ground_section(rep: Report) -> None:
    e = youngs_modulus_from_p_modulus_relation(
        np.array([1300.0, 1500.0]), np.array([110.0, 164.0]), 0.22
    )
    e_s = youngs_modulus_from_vs(np.array([1300.0, 1500.0]), np.array([110.0, 164.0]), 0.22)
    p = plate_stiffness(e, 0.22, radius_m=0.03)
    ratio = float(stiffness_ratio(0.22, radius_m=0.03))
    rows = [
        ["kh_g / C_g (a = 3 cm, nu = 0.22) [rad/m^2]", "1548", ratio],
        [
            "E, rho V^2 (1+nu)(1-2nu)/(1-nu) [MPa]",
            "13.8-35.3",
            f"{e[0] / 1e6:.1f}-{e[1] / 1e6:.1f}",
        ],
        [
            "E, 2 rho Vs^2 (1+nu) [MPa]",
            "(not in the paper)",
            f"{e_s[0] / 1e6:.1f}-{e_s[1] / 1e6:.1f}",
        ],
        ["kh_g [N/m]", "8e5-2e6", f"{p.kh_n_m[0]:.3g}-{p.kh_n_m[1]:.3g}"],
        ["C_g [N m/rad]", "5e2-1.4e3", f"{p.c_n_m_rad[0]:.3g}-{p.c_n_m_rad[1]:.3g}"],
    ]
    rep.results["poulos_davis"] = {
        "ratio": ratio,
        "E_pa": e,
        "E_from_vs_pa": e_s,
        "kh_g_n_m": p.kh_n_m,
        "c_g_n_m_rad": p.c_n_m_rad,
    }
    rep.section(
        "Sect. 5.1.1: Poulos & Davis (Eq. 17)",
        "The paper's E range for 'a shear wave velocity between 110 and 164 m/s' comes out of "
        "the relation that takes rho V^2 as the P-wave modulus; the shear-wave relation gives "
        "about three times more. The kh_g and C_g ranges follow from the paper's E range.",
    )
    rep.table(["quantity", "paper", "seislvl"], rows)


def _log_range(result: Any, name: str) -> str:
    """The accepted draws' range of one parameter, as 'low-high' (or '-')."""
    r = result.summary().get(f"accepted_log10_{name}_range")
    return "-" if not r else f"{10 ** r[0]:.2g}-{10 ** r[1]:.2g}"


def _inversion_sections(rep: Report, draws: int) -> None:
    rows, results = [], []
    fig21 = None
    published = {
        PRESETS[n].measured.number: (n, PRESETS[n].config.kh_g[0], PRESETS[n].config.c_g[0])
        for n in ("fig13", "fig15")
    }
    for row in TABLE1:
        preset = get_preset(f"table1-{row.number}")
        data = (row.fx_hz, row.fy_hz)
        fixed = monte_carlo(preset.config, data, draws=draws, seed=row.number, progress=False)
        res = monte_carlo(
            preset.config,
            data,
            draws=draws,
            seed=row.number,
            progress=False,
            priors=Priors(kv_g=(1e5, 1e8)),
        )
        entry: dict[str, Any] = {
            "row": row.number,
            "kv_g_fixed": fixed.summary(),
            "kv_g_free": res.summary(),
        }
        note = ""
        if row.number in published and fixed.trade_off is not None:
            name, kh, cg = published[row.number]
            f = horizontal_frequencies(preset.config, [kh], [cg], preset.config.kv_g[0])
            c2 = float(chi2(f, data, 0.3)[0])
            resid = fixed.trade_off.residual(kh, cg)
            entry["published_fit"] = {
                "preset": name,
                "kh_g": kh,
                "c_g": cg,
                "trade_off_residual": resid,
                "chi2": c2,
            }
            note = f"{name} fit: A/kh + B/C - 1 = {resid:+.3f}, chi2 = {c2:.2g}"
        results.append(entry)
        t = fixed.trade_off
        rows.append(
            [
                row.number,
                row.surface,
                f"{row.fx_hz}/{row.fy_hz}",
                preset.config.kv_g[0],
                fixed.chi2_min,
                t.a_n_m if t else float("nan"),
                t.b_n_m_rad if t else float("nan"),
                res.chi2_min,
                _log_range(fixed, "kh_g"),
                _log_range(fixed, "c_g"),
                _log_range(res, "kv_g"),
                note,
            ]
        )
        if row.number == 3:
            fig21 = res
    rep.results["table1_inversions"] = results
    rep.section(
        "Sect. 5.1.2: Table 1 inversions",
        f"{draws} log-uniform draws per row (kh_g 1e4-1e7 N/m, C_g 1e2-1e6 N m/rad, shared by "
        "the feet), sigma = 0.3 Hz; first with kv_g fixed by surface "
        f"({KV_G_HARD_FLOOR_N_M:.3g} N/m on hard floors, {KV_G_REGOLITH_N_M:.3g} N/m on sand), "
        "then with kv_g drawn too (1e5-1e8 N/m). With the centre of gravity in the attachment "
        "plane kv_g hardly matters, so both fit alike; a split between the two measured "
        "frequencies comes only from the unequal leg lengths, since the feet share their "
        "ground parameters here. Any "
        "best point is one of many on the trade-off curve A/kh_g + B/C_g = 1: the data fix "
        "the curve, not the point, so the table gives the curve (A, B) and the ranges the "
        "accepted draws span (chi2 <= chi2_min + 5.99), not a best point, which moves by up to "
        "100x between runs. For rows 1 and 6 the paper's fits are compared with the curve "
        "(0 = on it).",
    )
    rep.table(
        [
            "row",
            "surface",
            "measured [Hz]",
            "kv_g fixed",
            "chi2_min",
            "A [N/m]",
            "B [N m/rad]",
            "chi2_min kv free",
            "accepted kh_g [N/m]",
            "accepted C_g [N m/rad]",
            "accepted kv_g (free)",
            "published fit",
        ],
        rows,
    )
    if fig21 is not None:
        ax = plot_trade_off(fig21)
        ax.set_title(
            "Table 1 row 3 (CNES sand), kv_g drawn too: Fig. 21 analogue", fontsize="small"
        )
        rep.figure(
            ax.figure,
            "fig21_trade_off.png",
            "Fig. 21 analogue: Table 1 row 3, the run with kv_g drawn too",
        )


def _resonance_section(rep: Report, quick: bool) -> None:
    rows, results = [], {}
    diffs = []
    for name, rot in (("fig13", 12.0), ("fig14", -25.0)):
        config = get_preset(name).config
        rec = synthetic_lab_record(config, hours=1.0 if quick else 2.0, rotate_deg=rot, seed=7)
        tf, angle = relative_transfer(rec.test, rec.reference)
        tf_picks = pick_from_transfer(tf)
        psd_picks = pick_from_psd(rec.test)
        model = eigenmodes(config).horizontal_frequencies_hz
        results[name] = {
            "model_hz": model,
            "tf_hz": tf_picks.freq_hz,
            "psd_hz": psd_picks.freq_hz,
            "rotation_true_deg": rot,
            "rotation_found_deg": angle,
        }
        rows.append(
            [
                name,
                f"{model[0]:.2f}/{model[1]:.2f}",
                f"{tf_picks.freq_hz[0]:.2f}/{tf_picks.freq_hz[1]:.2f}",
                f"{psd_picks.freq_hz[0]:.2f}/{psd_picks.freq_hz[1]:.2f}",
                rot,
                angle,
            ]
        )
        track_tf = track_resonances(rec.test, rec.reference, window_s=600, progress=False)
        track_psd = track_resonances(rec.test, window_s=600, progress=False)
        diffs.append((track_tf.freq_hz - track_psd.freq_hz).ravel())
        if name == "fig14":
            fig = plot_relative_transfer(tf, tf_picks)
            rep.figure(
                fig,
                "sect33_relative_tf.png",
                "Synthetic lab hour (fig14): gain, phase, coherence and picks",
            )
    d = np.concatenate(diffs)
    d = d[np.isfinite(d)]
    rep.results["resonance_measurement"] = {
        **results,
        "psd_minus_tf_hz": d,
        "max_abs_diff_hz": float(np.abs(d).max()),
    }
    rep.section(
        "Sects. 3.3-3.4: measuring the resonances (synthetic lab records)",
        "Synthetic records at 200 sps per preset (10-minute windows for the histogram): "
        "coloured ground noise, the model's transfer "
        "function to a test sensor on the platform rotated by a known angle, independent "
        "self-noise on both sensors. The paper found PSD and transfer-function peaks within "
        f"0.3 Hz (Fig. 8); here over {d.size} window picks the largest difference is "
        f"{np.abs(d).max():.2f} Hz.",
    )
    rep.table(
        [
            "preset",
            "model [Hz]",
            "TF picks [Hz]",
            "PSD picks [Hz]",
            "rotation [deg]",
            "found [deg]",
        ],
        rows,
    )
    fig, ax = plt.subplots(figsize=(5, 3.5), layout="constrained")
    ax.hist(d, bins=np.arange(-0.4, 0.41, 0.05), color="tab:blue")
    ax.set_xlabel("PSD pick - TF pick [Hz]")
    ax.set_ylabel("windows x modes")
    rep.figure(fig, "fig8_psd_vs_tf.png", "Fig. 8 analogue: PSD vs transfer-function picks")


def _rotation_section(rep: Report, quick: bool) -> None:
    from seislvl.frequency import condition_number, default_layout, rotation_lever_arms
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

    config = get_preset("fig13").config
    near = hp3_wavefield()  # the Fig. 24 geometry
    far = hp3_wavefield(distance_m=300.0)
    d_near = fig24_distance_m()
    bands = ((10.0, 20.0), (30.0, 40.0))
    paper = {(10.0, 20.0): 141.0, (30.0, 40.0): 131.0}
    rows, results = [], {}
    motion = lvl_motion_from_sensors(config, near)
    tvec = transverse_axis(near)
    rate = tvec @ motion.rotation_rate
    ground = ground_motion_from_platform(
        config, motion.acceleration, motion.rotation_rate, motion.fs_hz
    )
    fits23 = {}
    for b in bands:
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
        fits23[b] = fit_phase_velocity(rate, motion.acceleration[2], motion.fs_hz, band_hz=b)
        vals[f"{d_near:.2f} m, six sensors at 100 sps"] = fits23[b].c_m_s
        vals[f"{d_near:.2f} m, six sensors, LVL response removed"] = fit_phase_velocity(
            tvec @ ground.rotation_rate, ground.acceleration[2], ground.fs_hz, band_hz=b
        ).c_m_s
        results[f"{b[0]:g}-{b[1]:g} Hz"] = vals
        rows += [
            [f"{b[0]:g}-{b[1]:g} Hz", k, v, paper[b] if k.endswith("100 sps") else ""]
            for k, v in vals.items()
        ]
    rep.results["phase_velocity"] = results
    lay = default_layout()
    arms = rotation_lever_arms(lay) * 1e3
    cond = float(condition_number(transfer_matrix(lay, [15.0]))[0])
    rep.results["six_sensor_inversion"] = {"lever_arm_mm": arms.tolist(), "cond_T": cond}
    rep.section(
        "Sect. 5.2, Fig. 23: phase velocity from rotation and acceleration (Eq. 20)",
        f"Synthetic Rayleigh waves at 150 m/s from HP3 {d_near:.3f} m away in the Fig. 24 "
        "geometry (foot 1 opposite the mole; no body waves: the paper used Kedar et al.'s "
        "simulations, Rayleigh pole 160 m/s, and found 141 and 131 m/s). The fig13 "
        "configuration carries the sensors; its rocking modes (42.5/44.7 Hz at the paper's "
        "kv_g = 1e6 N/m) make the LVL rotate more than the ground at 30-40 Hz, where Eq. 20 "
        "then fails. The default layout's inversion has lever arms of "
        f"{arms[0]:.1f} / {arms[1]:.1f} / {arms[2]:.1f} mm about X / Y / Z and cond(T) "
        f"{cond:.0f} at 15 Hz: the transverse axis (Y here) is barely sensed. Removing the "
        "LVL's mechanical response with the model (its response to rigid ground motion, "
        "seislvl.rotation.ground_frame) gives Eq. 20 the ground's motion: the estimate then equals "
        "the plane fit through the feet without correction, in both bands. The remaining "
        "+6 % at 1.13 m is the wavefront's curvature across the feet (300 m away: 150 m/s).",
    )
    rep.table(["band", "estimate", "c [m/s]", "paper [m/s]"], rows)
    fig, axes = plt.subplots(2, 2, figsize=(12, 6), layout="constrained", sharex="col")
    for k, b in enumerate(bands):
        sos = scipy.signal.butter(5, b, btype="band", fs=motion.fs_hz, output="sos")
        t = np.arange(rate.size) / motion.fs_hz
        axes[0, k].plot(t, scipy.signal.sosfiltfilt(sos, motion.acceleration[2]), color="k", lw=0.7)
        axes[0, k].set_ylabel("vertical acceleration [m/s^2]")
        axes[0, k].set_title(f"{b[0]:g}-{b[1]:g} Hz", fontsize="small")
        plot_rotation_fit(rate, motion.acceleration[2], motion.fs_hz, fits23[b], ax=axes[1, k])
    rep.figure(fig, "fig23_rotation.png", "Fig. 23 analogue: six-sensor estimates, 100 sps")

    draws = 40 if quick else 200
    cal = calibration_monte_carlo(
        config, near, draws=draws, seed=0, one_at_a_time_draws=10 if quick else 40
    )
    summ = cal.summary()
    rep.results["calibration"] = summ
    rows = [
        [band, 100 * v[0], 100 * v[1], 100 * v[2]] for band, v in summ["rms_ratio_median"].items()
    ]
    rep.section(
        "Table 3, Figs. 24-26: calibration errors",
        f"{draws} random draws of Table 3's errors (seed 0), inverted with the nominal "
        "transfer matrix. The paper: acceleration recovered to 0.35 %, rotation to about "
        "10 % in the worst case, phase velocity +-5 %, largest sources the VBB dip and the "
        "SP and VBB gains. Here the acceleration error matches and the ranking is similar, "
        "but the transverse rotation error is several times larger: it is about 2 mm (the "
        "sensor-output error) over the lever arm, and the default layout's lever arm about "
        f"the transverse axis is {arms[1]:.1f} mm (see the layout sensitivity below). "
        "Frequencies below 1 Hz are not inverted (the VBB gravity term makes T singular "
        f"there). Largest sources: {', '.join(summ['largest_error_sources'])}. "
        "Phase velocity: Eq. 20 on the platform motion, as the paper, gives "
        + " and ".join(f"{v['nominal']:.0f}" for v in summ["phase_velocity"].values())
        + " m/s without calibration errors (10-20 and 30-40 Hz); the rocking modes near "
        "42 Hz make the platform rotate more than the ground in 30-40 Hz. With the LVL's "
        "response removed (ground motion) it gives "
        + " and ".join(f"{v['nominal']:.0f}" for v in summ["phase_velocity_ground"].values())
        + " m/s, high by the wavefront's curvature across the feet. The spread about it "
        "follows the rotation error, which the default layout makes large; the layout "
        "sensitivity below gives it for each variant, the paper's +-10 % of the true value "
        "holds in none (the no-error estimate is already about +6 %).",
    )
    rep.table(
        [
            "band",
            "vertical acceleration RMS error [%]",
            "transverse rotation [%]",
            "vertical rotation [% of transverse]",
        ],
        rows,
    )
    rep.table(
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
        [
            [
                band,
                frame,
                v["p5"],
                v["median"],
                v["p95"],
                v["nominal"],
                v["true"],
                ", ".join(f"{100 * x:+.0f} %" for x in v["p5_p95_relative_to_true"]),
                ", ".join(f"{100 * x:+.0f} %" for x in v["p5_p95_relative_to_nominal"]),
            ]
            for key, frame in (("phase_velocity", "platform"), ("phase_velocity_ground", "ground"))
            for band, v in summ[key].items()
        ],
    )
    rep.table(
        ["error (alone)", "acceleration [%]", "rotation [%]"],
        [[k, 100 * v[0], 100 * v[1]] for k, v in summ["one_at_a_time"].items()],
    )
    rep.figure(
        plot_calibration_spectra(cal),
        "fig24_calibration_spectra.png",
        "Fig. 24 analogue: signal and calibration-error spectra",
    )
    rep.figure(
        plot_calibration_traces(cal),
        "fig25_calibration_traces.png",
        "Fig. 25 analogue: calibration noise in the time domain, 30-40 Hz",
    )
    rep.figure(
        plot_phase_velocity_histograms(cal, frame="both"),
        "fig26_phase_velocity.png",
        "Fig. 26 analogue: phase velocity under calibration errors, platform motion (top) "
        "and ground motion (bottom); black: true velocity",
    )

    sens = layout_sensitivity(config, near, draws=20 if quick else 60)
    rep.results["layout_sensitivity"] = sens

    def err(row: dict, band: str) -> str:
        return "singular" if row["singular"] else f"{100 * row['rotation_error'][band]:.1f}"

    def spread(row: dict, band: str) -> str:
        if row["singular"]:
            return "-"
        lo, hi = row["ground_phase_velocity_p5_p95"][band]
        return f"{lo:.0f} to {hi:.0f}"

    rep.section(
        "Sect. 5.2: what the rotation error depends on (layout sensitivity)",
        "The sources do not give the direction of the VBB pendulum arms, the heights of the "
        "proof masses relative to the CoG, nor which SP sits by which leg. Each row changes "
        "one of them from the default. The rotation error scales as one over the lever arm "
        "about the transverse axis; the paper's 10 % needs about 20 mm. It is reached if "
        "the VBB axes point inwards (their arms then lean outwards), if the VBB or the SP "
        "proof masses sit 5 cm above or below the centre of gravity, or without the Eq. 31 "
        "term; the vertical SP by leg 1 makes the matrix singular in this layout.",
    )
    rep.table(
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
    rep.figure(
        plot_layout_sensitivity(sens).figure,
        "layout_sensitivity.png",
        "Median transverse-rotation error by layout variant (dashed: the paper's 10 %)",
    )


def _real_data_section(rep: Report, data: DataDir | None) -> None:
    where = (
        f"{html.escape(str(data.path))} (from {data.source})"
        if data is not None
        else f"none found (give --data DIR or set {DATA_ENV})"
    )
    rep.results["real_data"] = {
        "data_dir": None if data is None else str(data.path),
        "source": None if data is None else data.source,
        "sections": rep.real_data,
    }
    rep.section(
        "Real InSight data",
        f"Data folder: {where}. Sections that can use the real InSight files, and whether "
        "they ran on them:",
    )
    rep.table(
        ["section", "file", "ran on real data", "detail"],
        [[e["section"], e["file"], "yes" if e["ran"] else "skipped", e["detail"]]
         for e in rep.real_data],
    )  # fmt: skip


def reproduce(
    out_dir: str | Path = "seislvl-report", *, quick: bool = False, data: str | Path | None = None
) -> Report:
    """Regenerate the paper's model results into ``out_dir``.

    Parameters
    ----------
    out_dir
        Folder for ``index.html``, ``results.json`` and the figures (created if needed).
        The report is built in a temporary sibling folder that replaces ``out_dir`` when
        complete: an error or an interruption leaves the previous report (or nothing).  An
        existing ``out_dir`` must be empty or a previous report.
    quick
        Coarser sweeps, 1e5 instead of 1e6 inversion draws, shorter synthetic records (about
        30 s instead of a few minutes, plus a one-time compilation of about 12 s).
    data
        Folder with the real InSight files (:func:`seislvl.data.find_data_dir`: default
        ``SEISLVL_DATA``, then the repository's ``../shared/data/insight``).  The report lists
        which sections ran on real data and which were skipped, and why.

    Returns
    -------
    Report

    Raises
    ------
    ConfigError
        If ``data`` or ``SEISLVL_DATA`` names something that is not a folder.
    DataError
        If ``out_dir`` is a file, is not writable, or is a folder holding other files.
    """
    data_dir = find_data_dir(data)
    out = _check_report_dir(out_dir)
    with replace_dir(out, "output") as tmp:  # the report appears whole or not at all
        rep = _build(Report(tmp), quick, data_dir)
    return replace(rep, out_dir=out)


def _check_report_dir(out_dir: str | Path) -> Path:
    """The report folder: new, empty or a previous report (which is replaced whole)."""
    out = check_output_dir(out_dir, "output")
    if out.is_dir():
        names = {p.name for p in out.iterdir()}
        if names and not {"index.html", "results.json"} <= names:
            raise DataError(
                "output",
                str(out_dir),
                "a new or empty folder, or a previous report (holding index.html and "
                "results.json), which is replaced as a whole",
            )
    return out


def _build(rep: Report, quick: bool, data_dir: DataDir | None) -> Report:
    rep.results["seislvl_version"] = __version__
    rep.results["quick"] = quick
    n = 13 if quick else 41
    draws = 100_000 if quick else 1_000_000
    sections = {
        "table1": lambda: _table1(rep),
        "ladder": lambda: _ladder(rep),
        "fig11": lambda: _fig11(rep),
        "sweeps": lambda: _sweeps(rep, n),
        "assumptions": lambda: _assumptions(rep, n),
        "transfer": lambda: _transfer_figures(rep, n),
        "transfer-matrix": lambda: _transfer_matrix(rep, data_dir),
        "decimation": lambda: _decimation(rep, data_dir),
        "ground": lambda: _ground_section(rep),
        "inversion": lambda: _inversion_sections(rep, draws),
        "resonance": lambda: _resonance_section(rep, quick),
        "rotation": lambda: _rotation_section(rep, quick),
        "real-data": lambda: _real_data_section(rep, data_dir),
    }
    timings = {}
    for k, (name, run) in enumerate(sections.items(), start=1):
        t0 = time.perf_counter()
        run()
        timings[name] = round(time.perf_counter() - t0, 2)
        print(
            f"reproduce: [{k}/{len(sections)}] {name}: {timings[name]:.1f} s",
            file=sys.stderr,
            flush=True,
        )
    rep.results["section_seconds"] = timings
    rep.write()
    return rep
