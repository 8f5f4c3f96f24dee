"""Command line: ``seislvl presets | modes | sweep | config | tilt | level | tf | response |
invert | ground | synth-noise | resonance | hp3 | rotation | calibration | fetch | reproduce``.

Invalid input is reported as one line on standard error (``seislvl: error: FIELD: invalid
value VALUE; allowed: RANGE``) with exit code 2, and nothing is written: every number is
checked (finite, in range) when the command line is parsed, every output path before
anything is computed, and every file is written under a temporary name and renamed into
place (:mod:`seislvl.io_safe`).  Files that cannot be read or written, text that is not
UTF-8, a numerical failure or lack of memory also end as one line and exit code 2; warnings
raised on the way are shown only when the command succeeds.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from seislvl import __version__
from seislvl.errors import ConfigError, DataError, SeislvlError
from seislvl.io_safe import (
    atomic_dir,
    atomic_path,
    atomic_write_text,
    check_output_dir,
    check_output_path,
    check_plot_path,
    save_figure,
)
from seislvl.model import (
    PRESETS,
    LVLConfig,
    config_to_dict,
    eigenmodes,
    get_preset,
    ground_tilt,
    level_leg_lengths,
    load_config,
    parse_field_value,
    with_fields,
)

__all__ = ["FREQ_MAX_HZ", "SYNTH_MAX_SAMPLES", "TF_MAX_POINTS", "main"]

#: Highest frequency accepted on the command line [Hz] (far above every LVL mode and every
#: InSight sampling rate; the model has no meaning there, and omega^2 stays well scaled).
FREQ_MAX_HZ = 1e4
#: Most frequencies of ``seislvl tf --n`` (measured working memory: about 1.3 kB per frequency
#: for the platform, 2.4 kB from the feet: 1.2-2.3 GiB at 1e6).
TF_MAX_POINTS = 1_000_000
#: Most points of ``seislvl sweep --n`` (one eigenvalue problem each).
SWEEP_MAX_POINTS = 10_000
#: Most samples per channel of ``seislvl synth-noise`` (``--hours`` x 3600 x ``--fs``): 48 h
#: at 200 sps.  It writes hour by hour (memory stays near 0.5 GiB); the bound is the disk.
SYNTH_MAX_SAMPLES = 34_560_000
#: MiniSEED written by ``synth-noise`` per sample per channel: two files, three channels,
#: 8-byte samples and the record headers [bytes].
SYNTH_BYTES_PER_SAMPLE = 49
#: Most draws of the Monte Carlo inversions and of the calibration Monte Carlo.
MAX_DRAWS = 100_000_000
MAX_CALIBRATION_DRAWS = 100_000


class _UsageError(SeislvlError):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse would exit; raise instead
        raise _UsageError(message)


def _number(
    lo: float | None = None,
    hi: float | None = None,
    *,
    lo_open: bool = False,
    integer: bool = False,
    what: str = "",
) -> Callable[[str], float]:
    """An argparse type: a finite number (an integer if ``integer``) in ``[lo, hi]``.

    ``lo_open`` makes the lower bound strict.  A refused value gives one line naming the
    option (argparse adds ``argument --NAME:``), the value and the allowed range.
    """
    parts = ["an integer" if integer else "a finite number"]
    if lo is not None:
        parts.append(f"{'>' if lo_open else '>='} {lo:g}")
    if hi is not None:
        parts.append(f"<= {hi:g}")
    allowed = " ".join(parts[:1]) + (" " + " and ".join(parts[1:]) if parts[1:] else "")
    allowed += f" {what}" if what else ""

    def parse(text: str) -> float:
        value: float | int
        try:
            value = int(text) if integer else float(text)
        except ValueError:
            try:  # an integer may be written 1e6
                value = float(text)
            except ValueError:
                value = math.nan
            if integer and math.isfinite(value) and value.is_integer():
                value = int(value)
        ok = isinstance(value, int) if integer else math.isfinite(value)
        if ok and lo is not None:
            ok = value > lo if lo_open else value >= lo
        if ok and hi is not None:
            ok = value <= hi
        if not ok:
            raise argparse.ArgumentTypeError(f"invalid value {text!r}; allowed: {allowed}")
        return value

    parse.__name__ = "number"
    return parse


_FINITE = _number()
_POSITIVE = _number(0, lo_open=True)
_FREQ = _number(0, FREQ_MAX_HZ, what="[Hz]")
_SEED = _number(0, 2**63 - 1, integer=True)
_STIFF = _number(0, 1e12, lo_open=True)
_RADIUS = _number(0, 1, lo_open=True, what="[m]")
_DISTANCE = _number(0, 1e3, lo_open=True, what="[m]")
_SPEED = _number(0, 1e5, lo_open=True, what="[m/s]")
_PLOT_HELP = "figure file; the format from its extension (.png if none)"


def _add_seed_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--seed",
        type=_SEED,
        default=0,
        help="seed of the random numbers, an integer >= 0 (default 0: the same output on "
        "every run)",
    )


def _add_layout_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--layout",
        type=Path,
        metavar="FILE.toml",
        help="six-sensor layout (default: the built-in one; `seislvl layout -o FILE` writes it)",
    )


def _add_config_args(p: argparse.ArgumentParser) -> None:
    g = p.add_mutually_exclusive_group()
    g.add_argument("--preset", help="preset name (see `seislvl presets`); default fig13")
    g.add_argument("--config", type=Path, help="configuration file (TOML)")
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="replace a field, e.g. kh_g=2e5 or kh_g=1e5,2e5,3e5 (repeatable)",
    )


def _add_data_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--data",
        type=Path,
        metavar="DIR",
        help="folder with the InSight files (default: $SEISLVL_DATA, then the repository's "
        "../shared/data/insight)",
    )


def _data_file(path: Path | str, args: argparse.Namespace) -> Path:
    """``path`` as given if it exists, else a bare file name looked up in the data folder."""
    from seislvl.data import data_file

    p = Path(path)
    if p.exists() or p.parent != Path("."):
        return p
    return data_file(p.name, getattr(args, "data", None))


def _config(args: argparse.Namespace) -> LVLConfig:
    if args.config is not None:
        config = load_config(args.config)
    else:
        config = get_preset("fig13" if args.preset is None else args.preset).config
    changes = {}
    for item in args.set:
        name, sep, value = item.partition("=")
        if not sep:
            raise _UsageError(f"--set expects FIELD=VALUE, got {item!r}")
        changes[name.strip()] = parse_field_value(name.strip(), value)
    return with_fields(config, **changes) if changes else config


def _json_safe(data: Any, path: str, bad: dict[str, dict[str, int]]) -> Any:
    """``data`` with numpy types made plain and NaN/inf made ``None`` (counted in ``bad``)."""
    if isinstance(data, dict):
        return {k: _json_safe(v, f"{path}.{k}" if path else str(k), bad) for k, v in data.items()}
    if isinstance(data, list | tuple):
        return [_json_safe(v, path, bad) for v in data]
    if isinstance(data, np.ndarray):
        return _json_safe(data.tolist(), path, bad)
    if isinstance(data, bool | np.bool_):
        return bool(data)
    if isinstance(data, np.integer):
        return int(data)
    if isinstance(data, float | np.floating):
        x = float(data)
        if math.isfinite(x):
            return x
        kind = "NaN" if math.isnan(x) else ("inf" if x > 0 else "-inf")
        counts = bad.setdefault(path or "(top level)", {})
        counts[kind] = counts.get(kind, 0) + 1
        return None
    return data


def _print_json(data: object) -> None:
    """Print ``data`` as strict JSON: a NaN or infinity becomes ``null``, and a top-level
    ``null_values`` entry says where and what it was (``json.dumps(allow_nan=False)``)."""
    bad: dict[str, dict[str, int]] = {}
    safe = _json_safe(data, "", bad)
    if bad and isinstance(safe, dict):
        safe["null_values"] = {
            where: "written as null: " + ", ".join(f"{n} {k}" for k, n in counts.items())
            for where, counts in bad.items()
        }
    print(json.dumps(safe, indent=1, allow_nan=False))


def _cmd_presets(args: argparse.Namespace) -> int:
    if args.json:
        _print_json([p.to_dict() for p in PRESETS.values()])
        return 0
    for p in PRESETS.values():
        print(f"{p.name:14s} {p.source}")
    return 0


def _cmd_modes(args: argparse.Namespace) -> int:
    config = _config(args)
    modes = eigenmodes(config, rotations=not args.translation_only)
    if args.json:
        _print_json(modes.to_dict())
        return 0
    pair = modes.horizontal_pair() if len(modes) >= 2 else ()
    direction = modes.direction_deg
    width = max([30, *(len(label) for label in modes.labels)])
    print(
        f"{'mode':>4} {'f [Hz]':>10}  {'label':{width}s} {'platform':>8} {'horiz.':>7} "
        f"{'azimuth':>8}"
    )
    for k, (f, label, share, hshare) in enumerate(
        zip(
            modes.frequencies_hz,
            modes.labels,
            modes.platform_share,
            modes.platform_horizontal_share,
            strict=True,
        )
    ):
        az = "" if np.isnan(direction[k]) or hshare < 0.01 else f"{direction[k]:.1f}"
        mark = " *" if k in pair else ""
        print(f"{k + 1:4d} {f:10.2f}  {label:{width}s} {share:8.3f} {hshare:7.3f} {az:>8}{mark}")
    print(
        "* the horizontal resonances (rule: seislvl.model.modes.horizontal_pair_indices); "
        "platform: platform share of kinetic energy; horiz.: share in platform horizontal "
        "translation; "
        "azimuth of that translation from +X [deg]"
    )
    return 0


def _cmd_sweep(args: argparse.Namespace) -> int:
    from seislvl.model import SWEEP_PARAMETERS, default_sweep_values, sweep

    config = _config(args)
    values = default_sweep_values(args.parameter, n=args.n)
    if args.min is not None or args.max is not None:
        lo = values[0] if args.min is None else args.min
        hi = values[-1] if args.max is None else args.max
        log = SWEEP_PARAMETERS[args.parameter][3]
        if log and (lo <= 0 or hi <= 0):
            raise _UsageError(f"--min/--max must be > 0 for {args.parameter}")
        values = np.geomspace(lo, hi, args.n) if log else np.linspace(lo, hi, args.n)
    result = sweep(config, args.parameter, values)
    if args.plot:
        from seislvl.plotting import plot_sweep

        ax = plot_sweep(result)
        save_figure(ax.figure, args.plot, dpi=120)
    if args.json:
        _print_json(result.to_dict())
        return 0
    print(result.format_text())
    return 0


def _cmd_config(args: argparse.Namespace) -> int:
    import tomli_w

    text = tomli_w.dumps(config_to_dict(_config(args)))
    if args.output:
        atomic_write_text(args.output, text, "--output")
    else:
        print(text, end="")
    return 0


def _cmd_tilt(args: argparse.Namespace) -> int:
    t = ground_tilt(args.lengths)
    if args.json:
        _print_json(
            {"tilt_x_deg": t.tilt_x_deg, "tilt_y_deg": t.tilt_y_deg, "total_deg": t.total_deg}
        )
    else:
        print(
            f"tilt X {t.tilt_x_deg:.2f} deg, tilt Y {t.tilt_y_deg:.2f} deg, "
            f"total {t.total_deg:.2f} deg"
        )
    return 0


def _cmd_level(args: argparse.Namespace) -> int:
    lengths = level_leg_lengths(args.tilt_x, args.tilt_y)
    if args.json:
        _print_json({"leg_lengths_m": list(lengths)})
    else:
        print("leg lengths [m]: " + ", ".join(f"{x:.4f}" for x in lengths))
    return 0


def _layout(args: argparse.Namespace):
    """The sensor layout: ``--layout FILE.toml`` or the default one."""
    from seislvl.frequency import default_layout, load_layout

    path = getattr(args, "layout", None)
    return default_layout() if path is None else load_layout(path)


def _write_layout(layout, path: Path) -> None:
    import tomli_w

    from seislvl.frequency import layout_to_dict

    atomic_write_text(path, tomli_w.dumps(layout_to_dict(layout)), "--output")


def _layout_lines(layout, freq_hz: float = 15.0) -> list[str]:
    """Lever arms and condition number of the six-sensor inversion (Eq. 22)."""
    d = _layout_dict(layout, freq_hz)
    arms, cond = d["lever_arm_mm"], d["cond_T"]
    return [
        f"six-sensor inversion at {freq_hz:g} Hz: lever arm about X {arms[0]:.1f} mm, "
        f"Y {arms[1]:.1f} mm, Z {arms[2]:.1f} mm; cond(T) {cond:.3g} (a rotation error is "
        "about the sensor-output error divided by the lever arm)"
    ]


def _layout_dict(layout, freq_hz: float = 15.0) -> dict:
    from seislvl.frequency import condition_number, rotation_lever_arms, transfer_matrix

    return {
        "lever_arm_mm": (rotation_lever_arms(layout, freq_hz) * 1e3).tolist(),
        "cond_T": float(condition_number(transfer_matrix(layout, [freq_hz]))[0]),
        "at_hz": freq_hz,
    }


def _cmd_layout(args: argparse.Namespace) -> int:
    from seislvl.frequency import layout_to_dict

    layout = _layout(args)
    if args.output is not None:
        _write_layout(layout, args.output)
    if args.json:
        _print_json({**layout_to_dict(layout), "inversion": _layout_dict(layout)})
        return 0
    print(f"{'sensor':7s} {'position [mm]':>24s} {'axis':>22s} {'arm':>22s}  source")
    for sn in layout.sensors:
        pos = ", ".join(f"{1e3 * x:6.1f}" for x in sn.position_m)
        ax = ", ".join(f"{x:6.3f}" for x in sn.axis)
        arm = ", ".join(f"{x:6.3f}" for x in sn.arm) if sn.is_pendulum else "-"
        print(f"{sn.name:7s} {pos:>24s} {ax:>22s} {arm:>22s}  {sn.source}")
    print(
        f"gravity {layout.gravity_m_s2} m/s^2, VBB rotation terms (Eq. 31) "
        f"{'on' if layout.rotation_sensitivity else 'off'}"
    )
    for line in _layout_lines(layout):
        print(line)
    if args.output is not None:
        print(f"wrote {args.output}")
    return 0


def _tf(config: LVLConfig, args: argparse.Namespace):
    from seislvl.frequency import frequency_response, point_output_operator, sensor_response

    if not (0 <= args.fmin < args.fmax):
        raise _UsageError(
            f"--fmin/--fmax must satisfy 0 <= fmin < fmax, got {args.fmin}, {args.fmax}"
        )
    freq = (
        np.geomspace(args.fmin, args.fmax, args.n)
        if args.fmin > 0
        else np.linspace(args.fmin, args.fmax, args.n)
    )
    inputs = "rigid" if args.input == "rigid" else "feet"
    layout = _layout(args)
    if args.output == "platform":
        tf = frequency_response(config, freq, inputs=inputs)
    elif args.output == "sensors" or args.output in layout.names:
        tf = sensor_response(config, freq, inputs=inputs, layout=layout)
        if args.output != "sensors":
            k = layout.names.index(args.output)
            tf = type(tf)(tf.freq_hz, tf.values[k : k + 1], (args.output,), tf.input_names)
    else:
        try:
            point = [float(x) for x in args.output.split(",")]
        except ValueError:
            point = []
        if len(point) != 3:
            raise _UsageError(
                f"--output must be platform, sensors, a sensor ({', '.join(layout.names)}) "
                f"or x,y,z in metres; got {args.output!r}"
            )
        try:
            op = point_output_operator(config, [point] * 3, np.eye(3))
        except ConfigError as exc:
            raise ConfigError("--output", args.output, f"x,y,z in metres: {exc.allowed}") from None
        names = tuple(f"point {c}" for c in "xyz")
        tf = frequency_response(config, freq, inputs=inputs, outputs=op, output_names=names)
    if args.input != "rigid":
        keep = [i for i, name in enumerate(tf.input_names) if name.startswith(args.input + " ")]
        tf = type(tf)(
            tf.freq_hz, tf.values[:, keep], tf.output_names, tuple(tf.input_names[i] for i in keep)
        )
    return tf


def _cmd_tf(args: argparse.Namespace) -> int:
    config = _config(args)
    tf = _tf(config, args)
    if args.csv:
        cols, header = [tf.freq_hz], ["freq_hz"]
        for o, out in enumerate(tf.output_names):
            for i, inp in enumerate(tf.input_names):
                cols += [tf.gain[o, i], tf.phase_deg[o, i]]
                header += [f"gain {out} / {inp}", f"phase_deg {out} / {inp}"]
        with atomic_path(args.csv, "--csv") as tmp:
            np.savetxt(
                tmp, np.column_stack(cols), delimiter=",", header=",".join(header), comments=""
            )
    if args.plot:
        from seislvl.plotting import plot_transfer_gain

        measured = None
        if args.measured:
            from seislvl.frequency import load_measured_gain

            measured = {tf.output_names[0]: load_measured_gain(str(args.measured))}
        pairs = [
            (o, i)
            for o in tf.output_names[:2]
            for i in tf.input_names
            if o.split()[-1] == i.split()[-1]
        ] or [(tf.output_names[0], tf.input_names[0])]
        ax = plot_transfer_gain(tf, pairs, measured=measured)
        save_figure(ax.figure, args.plot, dpi=120)
    if args.json:
        _print_json(tf.to_dict())
    elif not args.csv:
        print(
            f"{len(tf.output_names)} outputs x {len(tf.input_names)} inputs x "
            f"{tf.freq_hz.size} frequencies ({tf.freq_hz[0]:g}-{tf.freq_hz[-1]:g} Hz); "
            "peak gain of each output (rotations in rad/m):"
        )
        for o, out in enumerate(tf.output_names):
            i, f = np.unravel_index(np.argmax(tf.gain[o]), tf.gain[o].shape)
            print(
                f"  {out:14s} {tf.gain[o, i, f]:10.4g} at {tf.freq_hz[f]:8.2f} Hz "
                f"from {tf.input_names[i]}"
            )
    return 0


def _cmd_response(args: argparse.Namespace) -> int:
    from seislvl.response import (
        lvl_channel_export,
        read_channel_response,
        sensor_for_channel,
        write_lvl_inventory,
    )

    config = _config(args)
    try:
        cr = read_channel_response(_data_file(args.inventory, args), args.channel)
    except ConfigError as exc:
        if exc.field != "seed_id":
            raise
        raise ConfigError("--channel", exc.value, exc.allowed) from None
    if args.sensor is None and sensor_for_channel(cr.seed_id.split(".")[-1]) is None:
        raise ConfigError(
            "--sensor",
            None,
            f"a sensor of the layout for {cr.seed_id} (only VBB U/V/W channel codes are "
            "recognised; e.g. --sensor SP1 for the vertical SP, which is EHU on InSight)",
        )
    export = lvl_channel_export(
        config,
        cr,
        sensor=args.sensor,
        use_orientation=not args.ignore_orientation,
        x_azimuth_deg=args.x_azimuth,
    )
    check = write_lvl_inventory(export, args.output)
    if args.json:
        _print_json({"output": str(args.output), **export.to_dict(), "verification": check})
        return 0
    st = export.stage
    checks = [check[k] for k in ("obspy_response", "obspy_stage", "scipy_freqs_zpk")]
    gain_err = max(c["max_gain_error"] for c in checks)
    phase_err = max(c["max_phase_error_deg"] for c in checks)
    print(
        f"wrote {args.output}: {cr.seed_id} with an LVL stage ({export.sensor}, "
        f"{len(st.poles)} poles, {len(st.zeros)} zeros, A0 {st.normalization_factor:.6g} at "
        f"{st.normalization_frequency:g} Hz, stage gain {st.stage_gain:.6g}; Q equivalent at "
        f"{export.poles_zeros.reference_hz:.2f} Hz)"
    )
    print(f"orientation: {export.orientation}")
    print(
        f"read back with ObsPy (and SciPy freqs_zpk): within {100 * gain_err:.2f} % and "
        f"{phase_err:.2f} deg of the model over {export.band_hz[0]:g}-{export.band_hz[1]:.1f} Hz"
    )
    return 0


def _cmd_invert(args: argparse.Namespace) -> int:
    from seislvl.ground import Priors, mcmc, monte_carlo

    config = _config(args)
    priors = Priors(
        kh_g=tuple(args.kh_range),
        c_g=tuple(args.c_range),
        kv_g=tuple(args.kv_range) if args.kv_range else None,
    )
    progress = False if args.quiet else None
    data = (args.fx, args.fy)
    if args.sigma_dir is not None and args.directions is None:
        raise ConfigError("--sigma-dir", args.sigma_dir, "only with --directions DX DY")
    sigma_dir = 5.0 if args.sigma_dir is None else args.sigma_dir
    if args.plot is not None and (args.per_foot or args.method == "mcmc"):
        raise ConfigError(
            "--plot",
            str(args.plot),
            "only with --method mc and shared ground parameters (the Fig. 21 trade-off)",
        )
    if args.method == "mcmc":
        if args.per_foot or args.dask:
            raise _UsageError("--method mcmc takes neither --per-foot nor --dask")
        if args.directions is not None:
            raise ConfigError(
                "--directions",
                args.directions,
                "only with --method mc (the emcee sampler fits the frequencies alone)",
            )
        res = mcmc(
            config,
            data,
            sigma_hz=args.sigma,
            parameters=args.parameters,
            radius_m=args.radius,
            priors=priors,
            seed=args.seed,
            progress=progress,
        )
        out = {
            "method": "mcmc",
            "parameters": list(res.parameters),
            "acceptance_fraction": res.acceptance_fraction,
            "quantiles_5_50_95": res.quantiles(),
        }
        if args.json:
            _print_json(out)
        else:
            print(
                f"emcee, {res.samples.shape[0]} samples, acceptance "
                f"{res.acceptance_fraction:.2f}; 5/50/95 % quantiles:"
            )
            for k, q in res.quantiles().items():
                print(f"  {k:12s} " + "  ".join(f"{x:.4g}" for x in q))
        return 0
    res = monte_carlo(
        config,
        data,
        sigma_hz=args.sigma,
        draws=args.draws,
        seed=args.seed,
        priors=priors,
        per_foot=args.per_foot,
        progress=progress,
        dask=args.dask,
        directions_deg=args.directions,
        sigma_direction_deg=sigma_dir,
    )
    summary = res.summary()
    if args.directions is not None:
        summary["directions_deg"] = list(args.directions)
        summary["sigma_direction_deg"] = sigma_dir
    if args.plot and not args.per_foot:
        from seislvl.plotting import plot_trade_off

        ax = plot_trade_off(res)
        save_figure(ax.figure, args.plot, dpi=120)
    if args.json:
        _print_json(summary)
        return 0
    directions = (
        ""
        if args.directions is None
        else f", azimuths {args.directions[0]:g}/{args.directions[1]:g} +- {sigma_dir:g} deg"
    )
    print(
        f"{res.n_draws} draws, data {res.data_hz[0]:.2f}/{res.data_hz[1]:.2f} Hz, "
        f"sigma {res.sigma_hz} Hz{directions}: chi2_min = {res.chi2_min:.3g}, "
        f"{summary['n_accepted']} accepted (chi2 <= chi2_min + {res.delta_chi2})"
    )
    best = ", ".join(
        f"{k} = " + "/".join(f"{x:.3g}" for x in np.atleast_1d(v)) for k, v in res.best.items()
    )
    print(f"best: {best}")
    if res.trade_off is not None:
        t = res.trade_off
        print(
            f"trade-off A/kh_g + B/C_g = 1: A = {t.a_n_m:.4g} +- {t.a_err:.2g} N/m, "
            f"B = {t.b_n_m_rad:.4g} +- {t.b_err:.2g} N m/rad"
        )
    if summary["accepted_log10_kh_g_range"] is None:
        print("no draw came within keep_chi2: the model cannot fit these frequencies here")
    else:
        lo, hi = summary["accepted_log10_kh_g_range"]
        print(
            f"accepted kh_g spans 10^{lo:.2f}-10^{hi:.2f} N/m: the data fix the curve, "
            "not the point on it"
        )
    return 0


def _cmd_ground(args: argparse.Namespace) -> int:
    from seislvl.ground import (
        plate_stiffness,
        stiffness_ratio,
        youngs_modulus_from_p_modulus_relation,
        youngs_modulus_from_vs,
    )

    out: dict[str, float] = {}
    if args.E is not None:
        e = args.E
    elif args.rho is not None and (args.vs is not None or args.vp_modulus is not None):
        if args.vs is not None:
            e = youngs_modulus_from_vs(args.rho, args.vs, args.nu)
            out["E_from_vs_pa"] = e
        else:
            e = youngs_modulus_from_p_modulus_relation(args.rho, args.vp_modulus, args.nu)
            out["E_from_p_modulus_relation_pa"] = e
    else:
        raise _UsageError("give --E, or --rho with --vs (or --v-p-modulus)")
    p = plate_stiffness(e, args.nu, radius_m=args.radius)
    out.update(
        {
            "E_pa": float(e),
            "nu": args.nu,
            "radius_m": args.radius,
            "kh_g_n_m": float(p.kh_n_m),
            "c_g_n_m_rad": float(p.c_n_m_rad),
            "kv_g_n_m": float(p.kv_n_m),
            "kh_over_c_rad_m2": float(stiffness_ratio(args.nu, radius_m=args.radius)),
        }
    )
    if args.json:
        _print_json(out)
    else:
        for k, v in out.items():
            print(f"{k:28s} {v:.5g}")
    return 0


def _cmd_synth_noise(args: argparse.Namespace) -> int:
    from seislvl.records import write_lab_record

    samples = args.hours * 3600.0 * args.fs
    if samples > SYNTH_MAX_SAMPLES:
        gib = samples * SYNTH_BYTES_PER_SAMPLE / 2**30
        longest = SYNTH_MAX_SAMPLES / (3600.0 * args.fs)
        raise ConfigError(
            "--hours",
            args.hours,
            f"<= {longest:.3g} h at --fs {args.fs:g} ({SYNTH_MAX_SAMPLES:.1e} samples per "
            f"channel, about {SYNTH_MAX_SAMPLES * SYNTH_BYTES_PER_SAMPLE / 2**30:.1f} GiB of "
            f"MiniSEED; {args.hours:g} h would write about {gib:.3g} GiB)",
        )
    if samples < 2:
        raise ConfigError("--hours", args.hours, f"at least two samples at --fs {args.fs:g}")
    import shutil

    need = samples * SYNTH_BYTES_PER_SAMPLE
    free = shutil.disk_usage(args.output.parent if not args.output.exists() else args.output)
    if need > 0.9 * free.free:
        raise ConfigError(
            "--output",
            str(args.output),
            f"a folder with room for {need / 2**30:.3g} GiB ({free.free / 2**30:.3g} GiB free)",
        )
    with atomic_dir(args.output, "--output") as tmp:
        names = [
            p.name
            for p in write_lab_record(
                _config(args),
                tmp,
                hours=args.hours,
                fs_hz=args.fs,
                rotate_deg=args.rotate,
                seed=args.seed,
            )
        ]
    test, ref = (args.output / name for name in names)
    print(
        f"wrote {test} (on the LVL) and {ref} (reference on the ground): "
        f"{args.hours:g} h at {args.fs:g} sps, test sensor rotated {args.rotate:g} deg"
    )
    return 0


def _read_stream(path: Path | str, args: argparse.Namespace | None = None) -> object:
    """A MiniSEED (or any ObsPy-readable) file, or NET.STA.LOC.CHA from an SDS archive."""
    import obspy

    if args is not None and args.sds is not None:
        from obspy.clients.filesystem.sds import Client

        if not (args.start and args.end):
            raise _UsageError("--sds needs --start and --end")
        parts = str(path).split(".")
        if len(parts) != 4:
            raise _UsageError(f"with --sds give NET.STA.LOC.CHA (wildcards allowed), got {path}")
        try:
            t1, t2 = obspy.UTCDateTime(args.start), obspy.UTCDateTime(args.end)
        except Exception as exc:  # ObsPy raises several types for bad times
            raise _UsageError(f"bad --start/--end: {exc}") from None
        st = Client(str(args.sds)).get_waveforms(*parts, t1, t2)
        if not st:
            raise _UsageError(f"no data for {path} in {args.sds} between {t1} and {t2}")
        return st
    try:
        return obspy.read(str(path))
    except Exception as exc:  # ObsPy raises many types for unreadable files
        raise _UsageError(f"cannot read {path}: {exc}") from None


def _model_name(args: argparse.Namespace) -> str:
    if getattr(args, "config", None) is not None:
        name = f"configuration {args.config}"
    else:
        name = f"preset {args.preset or 'fig13'}"
    return name + (" (with --set)" if args.set else "")


def _windowed_record(args: argparse.Namespace, inventory: object) -> tuple | None:
    """For a test and a reference file longer than one window (no SDS, no inventory, no
    Dask): the record is read window by window from disk instead of at once, so memory
    stays at one window (``seislvl.records.resonance.relative_transfer_from_files``).  Returns
    (prepared test, None, sampling rate, duration) or None."""
    from seislvl.records import PreparedRecord, record_span

    if args.sds or inventory is not None or not args.reference or not args.window or args.dask:
        return None
    t0, t1, fs = record_span(str(_data_file(args.test, args)))
    if t1 - t0 <= args.window:
        return None
    return PreparedRecord(None, "counts", ()), None, fs, t1 - t0


def _cmd_resonance(args: argparse.Namespace) -> int:
    import obspy

    from seislvl.records import (
        check_band,
        pick_from_psd,
        pick_from_transfer,
        prepare_record,
        relative_transfer,
        track_resonances,
    )

    config = _config(args)
    inventory = None
    if args.inventory is not None:
        path = _data_file(args.inventory, args)
        try:
            inventory = obspy.read_inventory(str(path))
        except Exception as exc:  # ObsPy raises many types for unreadable files
            raise ConfigError("--inventory", str(path), f"a StationXML file ({exc})") from None
    windowed = _windowed_record(args, inventory)
    if windowed is not None:  # a long lab record: read window by window from disk
        test, ref, fs, duration = windowed
    else:
        test = prepare_record(
            _read_stream(args.test if args.sds else _data_file(args.test, args), args),
            inventory,
            remove_response=args.remove_response,
        )
        ref = None
        if args.reference:
            ref = prepare_record(
                _read_stream(
                    args.reference if args.sds else _data_file(args.reference, args), args
                ),
                inventory,
                remove_response=args.remove_response,
            )
        fs = float(test.stream[0].stats.sampling_rate)
        duration = test.stream[0].stats.npts * test.stream[0].stats.delta
    out: dict[str, object] = {"steps": list(test.steps), "units": test.units}
    band_check = check_band(
        tuple(args.band),
        fs,
        eigenmodes(config).horizontal_frequencies_hz,
        model=_model_name(args),
    )
    out["band_check"] = band_check.to_dict()
    if not args.json:
        for step in test.steps:
            print(f"done: {step}")
    if not band_check.can_pick and not args.force:
        out["picks"] = None
        if args.plot:
            from seislvl.plotting import plot_horizontal_psd

            if test.stream is None:  # the windowed path read no samples yet
                test = prepare_record(_read_stream(_data_file(args.test, args), args), None)

            fig = plot_horizontal_psd(
                test.stream,
                segment_s=args.segment,
                units=test.units,
                predicted_hz=band_check.predicted_hz,
            ).figure
            save_figure(fig, args.plot, dpi=120)
        if args.json:
            _print_json(out)
        print(f"seislvl: no picks: {band_check.statement}", file=sys.stderr)
        return 2
    band = band_check.band_hz
    track = None
    if windowed is not None:
        from seislvl.records import relative_transfer_from_files

        w = relative_transfer_from_files(
            str(_data_file(args.test, args)),
            str(_data_file(args.reference, args)),
            window_s=args.window,
            segment_s=args.segment,
        )
        tf = w.transfer
        picks = pick_from_transfer(tf, band_hz=band)
        out["rotation_deg"] = w.angle_deg
        out["read"] = f"window by window from disk ({args.window:g} s windows)"
        track = w.track(band_hz=band)
    elif ref is not None:
        tf, angle = relative_transfer(test.stream, ref.stream, segment_s=args.segment)
        picks = pick_from_transfer(tf, band_hz=band)
        out["rotation_deg"] = angle
    else:
        tf, picks = None, pick_from_psd(test.stream, segment_s=args.segment, band_hz=band)
    out["picks"] = picks.to_dict()
    if track is None and args.window and args.window < duration:
        track = track_resonances(
            test.stream,
            None if ref is None else ref.stream,
            window_s=args.window,
            segment_s=args.segment,
            band_hz=band,
            progress=False if args.quiet else None,
            dask=args.dask,
        )
    if track is not None:
        out["track"] = {
            "start_times": [str(t) for t in track.start_times],
            "freq_hz": np.where(np.isnan(track.freq_hz), None, track.freq_hz).tolist(),
            "scatter_hz": np.where(np.isnan(track.scatter_hz), None, track.scatter_hz).tolist(),
            "flags": list(track.flags),
        }
    if args.plot:
        from seislvl.plotting import plot_horizontal_psd, plot_relative_transfer, plot_track

        if tf is not None:
            fig = plot_relative_transfer(tf, picks)
        else:
            fig = plot_horizontal_psd(
                test.stream,
                picks,
                segment_s=args.segment,
                units=test.units,
                predicted_hz=band_check.predicted_hz,
            ).figure
        save_figure(fig, args.plot, dpi=120)
        if track is not None:
            path = args.plot.with_name(args.plot.stem + "_track" + args.plot.suffix)
            save_figure(plot_track(track).figure, path, dpi=120)
    refusal = None
    if args.invert:
        reasons = []
        if picks.flagged:
            reasons.append(f"flagged picks ({picks.flag_text()})")
        if not band_check.can_pick:
            reasons.append(band_check.statement)
        if reasons and not args.force:
            refusal = "; ".join(reasons)
        else:
            from seislvl.ground import monte_carlo

            res = monte_carlo(
                config,
                picks.freq_hz,
                draws=args.draws,
                seed=0,
                progress=False if args.quiet else None,
            )
            out["inversion"] = res.summary()
            if reasons:
                out["inversion"]["forced_despite"] = reasons
    if refusal is not None:
        out["inversion"] = {"refused": refusal}
    if args.json:
        _print_json(out)
    else:
        print(f"band check: {band_check.statement}")
        if "rotation_deg" in out:
            print(f"test sensor rotated {out['rotation_deg']:.2f} deg from the reference")
        for k in range(2):
            quality = (
                f"prominence {picks.prominence[k]:.1f}, width "
                + (f"{picks.width_hz[k]:.2f} Hz" if np.isfinite(picks.width_hz[k]) else "open")
                + f", {picks.edge_distance_hz[k]:.2f} Hz from the band edge"
                + (
                    f", coherence {picks.coherence[k]:.2f}"
                    if np.isfinite(picks.coherence[k])
                    else ""
                )
            )
            flag = f"  FLAGGED: {', '.join(picks.flags[k])}" if picks.flags[k] else ""
            print(
                f"resonance {picks.freq_hz[k]:7.2f} +- {picks.uncertainty_hz[k]:.2f} Hz, "
                f"direction {picks.direction_deg[k]:6.1f} deg ({picks.method}; {quality}){flag}"
            )
        if track is not None:
            n_bad = sum(1 for fl in track.flags if fl)
            print(
                f"{len(track.start_times)} windows of {args.window:g} s ({n_bad} flagged, NaN): "
                "scatter " + "/".join(f"{x:.2f}" for x in track.scatter_hz) + " Hz"
            )
        if "inversion" in out and refusal is None:
            inv = out["inversion"]
            print(f"inversion: chi2_min {inv['chi2_min']:.3g}, trade-off {inv.get('trade_off')}")
            for reason in inv.get("forced_despite", []):
                print(f"inversion forced (--force) despite: {reason}")
    if refusal is not None:
        print(
            f"seislvl: error: --invert: refused: {refusal}; allowed: unflagged picks (or --force)",
            file=sys.stderr,
        )
        return 2
    return 0


def _cmd_hp3(args: argparse.Namespace) -> int:
    from seislvl.rotation import (
        hp3_wavefield,
        lvl_motion_from_sensors,
        six_sensor_stream,
        write_hp3,
    )

    config, layout = _config(args), _layout(args)
    rec = hp3_wavefield(
        distance_m=args.distance, azimuth_deg=args.azimuth, phase_velocity=args.c, seed=args.seed
    )
    motion = lvl_motion_from_sensors(config, rec, layout=layout)
    with atomic_dir(args.output, "--output") as tmp:
        names = [Path(p).name for p in write_hp3(rec, str(tmp))]
        six_sensor_stream(motion.outputs, motion.fs_hz).write(
            str(tmp / "six_sensors.mseed"), format="MSEED", encoding="FLOAT64"
        )
    mseed, meta = (args.output / name for name in names)
    six = args.output / "six_sensors.mseed"
    print(
        f"wrote {mseed} and {meta}: Rayleigh waves at {args.c:g} m/s from "
        f"{float(np.linalg.norm(rec.source_xy)):.3f} m, azimuth {args.azimuth:g} deg, "
        f"{rec.fs_hz:g} sps"
    )
    print(
        f"wrote {six}: the six sensor outputs [m/s^2] at {motion.fs_hz:g} sps through the "
        "LVL model (VBB U/V/W at location 02, SP1-SP3 as ?HU/?HV/?HW at 65)"
    )
    return 0


def _cmd_rotation(args: argparse.Namespace) -> int:
    from seislvl.rotation import (
        fit_phase_velocity,
        ground_motion_from_platform,
        lvl_motion_from_sensors,
        read_hp3,
        rotation_from_feet,
        transverse_axis,
    )

    band = tuple(args.band)
    layout = _layout(args)
    orientation = "default layout" if args.layout is None else f"layout {args.layout}"
    if args.inventory is not None:
        import obspy

        from seislvl.frequency import layout_from_inventory

        path = _data_file(args.inventory, args)
        try:
            inv = obspy.read_inventory(str(path))
        except Exception as exc:  # ObsPy raises many types for unreadable files
            raise ConfigError("--inventory", str(path), f"a StationXML file ({exc})") from None
        layout = layout_from_inventory(inv, x_azimuth_deg=args.x_azimuth, base=layout)
        orientation += (
            f", VBB U/V/W azimuths and dips from {path.name} (LVL +X at azimuth "
            f"{args.x_azimuth:g} deg)"
        )
    if args.records.is_file():
        return _rotation_from_six_channels(args, layout, orientation, band)
    if args.output is not None:
        raise ConfigError(
            "--output", str(args.output), "only with a six-channel MiniSEED record (not a folder)"
        )
    rec = read_hp3(str(args.records))
    feet = rotation_from_feet(rec, geometric_correction=not args.no_correction)
    fit_feet = fit_phase_velocity(
        feet.transverse_rate, feet.vertical_acceleration, rec.fs_hz, band_hz=band
    )
    config = _config(args)
    motion = lvl_motion_from_sensors(config, rec, layout=layout)
    rate = transverse_axis(rec) @ motion.rotation_rate
    fit_sens = fit_phase_velocity(rate, motion.acceleration[2], motion.fs_hz, band_hz=band)
    ground = ground_motion_from_platform(
        config, motion.acceleration, motion.rotation_rate, motion.fs_hz, feet_xy=rec.feet_xy
    )
    fit_ground = fit_phase_velocity(
        transverse_axis(rec) @ ground.rotation_rate, ground.acceleration[2], ground.fs_hz,
        band_hz=band,
    )  # fmt: skip
    out = {
        "band_hz": list(band),
        "sensor_orientation": orientation,
        "feet": {"c_m_s": fit_feet.c_m_s, "c_err_m_s": fit_feet.c_err_m_s},
        "sensors": {
            "c_m_s": fit_sens.c_m_s,
            "c_err_m_s": fit_sens.c_err_m_s,
            "fs_hz": motion.fs_hz,
        },
        "ground": {
            "c_m_s": fit_ground.c_m_s,
            "c_err_m_s": fit_ground.c_err_m_s,
            **ground.to_dict(),
        },
        "inversion": _layout_dict(layout),
    }
    if args.plot:
        from seislvl.plotting import plot_rotation_fit

        fig = plot_rotation_fit(
            feet.transverse_rate, feet.vertical_acceleration, rec.fs_hz, fit_feet
        ).figure
        save_figure(fig, args.plot, dpi=120)
    if args.json:
        _print_json(out)
    else:
        print(f"sensor orientations: {orientation}")
        print(
            f"band {band[0]:g}-{band[1]:g} Hz: phase velocity from the feet "
            f"{fit_feet.c_m_s:.1f} +- {fit_feet.c_err_m_s:.1f} m/s, from the six sensors "
            f"(100 sps) {fit_sens.c_m_s:.1f} +- {fit_sens.c_err_m_s:.1f} m/s, with the LVL "
            f"response removed {fit_ground.c_m_s:.1f} +- {fit_ground.c_err_m_s:.1f} m/s"
        )
        print(str(ground))
        for line in _layout_lines(layout):
            print(line)
    return 0


def _rotation_from_six_channels(args: argparse.Namespace, layout, orientation: str, band) -> int:
    """`seislvl rotation RECORD.mseed`: the six SEIS channels -> Eq. 22 inverted -> rotation
    rates (?J? channels) and the phase velocity of Eq. 20."""
    import math

    import obspy

    from seislvl.rotation import (
        MIN_INVERSION_FREQ_HZ,
        LVLMotion,
        fit_phase_velocity,
        ground_motion_from_platform,
        lvl_motion_from_outputs,
        outputs_from_stream,
        rotation_stream,
    )

    try:
        st = obspy.read(str(args.records))
    except Exception as exc:  # ObsPy raises many types for unreadable files
        raise DataError("records", str(args.records), f"a MiniSEED file ({exc})") from None
    y, fs = outputs_from_stream(st, layout)
    motion = lvl_motion_from_outputs(y, fs, layout=layout)
    if not math.isfinite(args.source_azimuth):
        raise ConfigError("--source-azimuth", args.source_azimuth, "a finite angle [deg]")
    a = math.radians(args.source_azimuth)
    transverse = np.array([math.sin(a), -math.cos(a), 0.0])  # z x p, p from the source inwards
    rate = transverse @ motion.rotation_rate
    fit = fit_phase_velocity(rate, motion.acceleration[2], fs, band_hz=band)
    ground = ground_motion_from_platform(
        _config(args), motion.acceleration, motion.rotation_rate, fs,
        min_freq_hz=MIN_INVERSION_FREQ_HZ,
    )  # fmt: skip
    fit_ground = fit_phase_velocity(
        transverse @ ground.rotation_rate, ground.acceleration[2], fs, band_hz=band
    )
    out = {
        "band_hz": list(band),
        "sensor_orientation": orientation,
        "source_azimuth_deg": args.source_azimuth,
        "sensors": {"c_m_s": fit.c_m_s, "c_err_m_s": fit.c_err_m_s, "fs_hz": fs},
        "ground": {
            "c_m_s": fit_ground.c_m_s,
            "c_err_m_s": fit_ground.c_err_m_s,
            **ground.to_dict(),
        },
        "frame_written": args.frame if args.output is not None else None,
        "inversion": _layout_dict(layout),
    }
    if args.output is not None:
        if args.frame == "ground":
            motion = LVLMotion(fs, ground.acceleration, ground.rotation_rate, motion.outputs)
        rot = rotation_stream(motion, network=st[0].stats.network, station=st[0].stats.station)
        with atomic_path(args.output, "--output") as tmp:
            rot.write(str(tmp), format="MSEED", encoding="FLOAT64")
        out["wrote"] = str(args.output)
    if args.json:
        _print_json(out)
        return 0
    print(f"sensor orientations: {orientation}; six channels at {fs:g} sps")
    print(
        f"band {band[0]:g}-{band[1]:g} Hz: phase velocity from the six sensors "
        f"{fit.c_m_s:.1f} +- {fit.c_err_m_s:.1f} m/s (source azimuth {args.source_azimuth:g} deg), "
        f"with the LVL response removed {fit_ground.c_m_s:.1f} +- {fit_ground.c_err_m_s:.1f} m/s"
    )
    print(str(ground))
    for line in _layout_lines(layout):
        print(line)
    if args.output is not None:
        print(
            f"wrote {args.output}: {args.frame} rotation rates about X, Y, Z [rad/s] "
            "(?J1, ?J2, ?JZ)"
        )
    return 0


def _cmd_calibration(args: argparse.Namespace) -> int:
    from seislvl.rotation import calibration_monte_carlo, hp3_wavefield

    rec = hp3_wavefield(distance_m=args.distance, seed=args.seed)
    layout = _layout(args)
    res = calibration_monte_carlo(
        _config(args), rec, layout=layout, draws=args.draws, seed=args.seed
    )
    summary = {**res.summary(), "inversion": _layout_dict(layout)}
    if args.plot:
        from seislvl.plotting import plot_phase_velocity_histograms

        save_figure(plot_phase_velocity_histograms(res).figure, args.plot, dpi=120)
    if args.json:
        _print_json(summary)
        return 0
    for band, (acc, rot, rot_z) in summary["rms_ratio_median"].items():
        print(
            f"{band}: median RMS error, vertical acceleration {100 * acc:.2f} %, transverse "
            f"rotation {100 * rot:.1f} %, vertical rotation {100 * rot_z:.1f} % (of the "
            "transverse rotation)"
        )
    for key, frame in (("phase_velocity", "platform"), ("phase_velocity_ground", "ground")):
        for band, v in summary[key].items():
            true = "" if v["true"] is None else f" (true {v['true']:g} m/s)"
            print(
                f"{band}: phase velocity ({frame} motion) p5-p50-p95 {v['p5']:.1f} / "
                f"{v['median']:.1f} / {v['p95']:.1f} m/s, without calibration errors "
                f"{v['nominal']:.1f} m/s{true}"
            )
    print("largest rotation error sources: " + ", ".join(summary["largest_error_sources"]))
    for line in _layout_lines(layout):
        print(line)
    return 0


def _cmd_fetch(args: argparse.Namespace) -> int:
    from seislvl.data import DATA_ENV
    from seislvl.response import fetch_inventory, fetch_waveforms

    if (args.start is None) != (args.end is None):
        raise ConfigError("--start/--end", (args.start, args.end), "both or neither")
    where = dict(
        network=args.network,
        station=args.station,
        location=args.location,
        channel=args.channel,
        data_centre=args.data_centre,
        timeout_s=args.timeout,
    )
    stem = f"{args.network}.{args.station}.{args.location}.{args.channel.rstrip('?*')}"
    inv = fetch_inventory(**where)
    args.output.mkdir(parents=True, exist_ok=True)
    xml = args.output / f"{stem}_inventory.xml"
    with atomic_path(xml, "--output") as tmp:
        inv.write(str(tmp), format="STATIONXML")
    n = sum(len(sta) for net in inv for sta in net)
    print(f"wrote {xml}: {n} channel(s) with responses from {args.data_centre}")
    if args.start is not None:
        st = fetch_waveforms(args.start, args.end, **where)
        mseed = args.output / f"{stem}_raw.mseed"
        with atomic_path(mseed, "--output") as tmp:
            st.write(str(tmp), format="MSEED")
        print(f"wrote {mseed}: {len(st)} trace(s), {sum(tr.stats.npts for tr in st)} samples")
    print(f"use it with --data {args.output} or {DATA_ENV}={args.output}")
    return 0


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from seislvl.report import reproduce

    rep = reproduce(args.output, quick=args.quick, data=args.data)
    print(f"wrote {rep.index_html} and {rep.out_dir / 'results.json'}")
    return 0


def _parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="seislvl", description="The SEIS leveling-system (LVL) model of Fayon et al. (2018)."
    )
    p.add_argument("--version", action="version", version=f"seislvl {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    s = sub.add_parser("presets", help="list the presets and their sources")
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=_cmd_presets)

    s = sub.add_parser("modes", help="all eigenmodes of a configuration")
    _add_config_args(s)
    s.add_argument(
        "--translation-only", action="store_true", help="12-DOF translation-only model (Sect. 4.2)"
    )
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=_cmd_modes)

    s = sub.add_parser("sweep", help="horizontal frequencies against one parameter")
    from seislvl.model import SWEEP_PARAMETERS

    s.add_argument("parameter", choices=list(SWEEP_PARAMETERS))
    _add_config_args(s)
    s.add_argument("--min", type=_FINITE, help="first value (default: the parameter's range)")
    s.add_argument("--max", type=_FINITE, help="last value (default: the parameter's range)")
    s.add_argument(
        "--n", type=_number(2, SWEEP_MAX_POINTS, integer=True), default=21, help="points"
    )
    s.add_argument("--json", action="store_true")
    s.add_argument("--plot", metavar="FILE.png", help=_PLOT_HELP)
    s.set_defaults(func=_cmd_sweep, outputs={"plot": "plot"})

    s = sub.add_parser("config", help="print or write a configuration as TOML")
    _add_config_args(s)
    s.add_argument("-o", "--output", metavar="FILE.toml")
    s.set_defaults(func=_cmd_config, outputs={"output": "file"})

    s = sub.add_parser("tilt", help="ground tilt from three leg lengths [m]")
    s.add_argument("lengths", type=_FINITE, nargs=3, metavar="L")
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=_cmd_tilt)

    s = sub.add_parser("level", help="leg lengths that level the platform on a slope")
    s.add_argument("--tilt-x", type=_FINITE, required=True, help="ground slope along X [deg]")
    s.add_argument("--tilt-y", type=_FINITE, default=0.0, help="ground slope along Y [deg]")
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=_cmd_level)

    s = sub.add_parser("tf", help="transfer function ground -> LVL (-> sensors)")
    _add_config_args(s)
    s.add_argument(
        "--input",
        default="rigid",
        choices=["rigid", "foot1", "foot2", "foot3"],
        help="ground motion: the same under all feet, or under one foot",
    )
    s.add_argument(
        "--output",
        default="platform",
        help="platform, sensors, a sensor name (e.g. SP1, 'VBB U') or x,y,z [m]",
    )
    s.add_argument("--fmin", type=_FREQ, default=0.1, help="lowest frequency [Hz]")
    s.add_argument("--fmax", type=_FREQ, default=100.0, help="highest frequency [Hz]")
    s.add_argument(
        "--n",
        type=_number(2, TF_MAX_POINTS, integer=True),
        default=2000,
        help="number of frequencies (log-spaced from fmin > 0)",
    )
    g = s.add_mutually_exclusive_group()
    g.add_argument("--json", action="store_true")
    g.add_argument("--csv", metavar="FILE")
    s.add_argument("--plot", metavar="FILE.png", help=_PLOT_HELP)
    s.add_argument(
        "--measured",
        type=Path,
        metavar="CSV",
        help="measured gain (frequency, gain) to draw with --plot",
    )
    _add_layout_arg(s)
    s.set_defaults(func=_cmd_tf, outputs={"plot": "plot", "csv": "file"})

    s = sub.add_parser("response", help="append the LVL stage to a channel's response")
    _add_config_args(s)
    s.add_argument(
        "--inventory",
        type=Path,
        required=True,
        help="StationXML or RESP file (a bare name is also looked up in the data folder)",
    )
    _add_data_arg(s)
    s.add_argument("--channel", help="NET.STA.LOC.CHA (may be left out for a one-channel file)")
    s.add_argument("--sensor", help="sensor of the layout (default: VBB U/V/W from the code)")
    s.add_argument(
        "--ignore-orientation",
        action="store_true",
        help="keep the layout's sensor axis instead of the inventory's azimuth and dip",
    )
    s.add_argument(
        "--x-azimuth", type=_FINITE, default=0.0, help="geographic azimuth of the LVL +X axis [deg]"
    )
    s.add_argument("--json", action="store_true")
    s.add_argument("-o", "--output", required=True, metavar="OUT.xml")
    s.set_defaults(func=_cmd_response, outputs={"output": "file"})

    s = sub.add_parser("invert", help="ground parameters from two resonance frequencies")
    _add_config_args(s)
    s.add_argument(
        "--fx",
        type=_FREQ,
        required=True,
        help="measured resonance along the LVL's X axis (Table 1's f_x) [Hz]; the model's pair "
        "and the data are compared sorted, so which is which does not change chi2",
    )
    s.add_argument(
        "--fy",
        type=_FREQ,
        required=True,
        help="measured resonance along the LVL's Y axis (Table 1's f_y) [Hz]",
    )
    s.add_argument(
        "--sigma",
        type=_number(0, FREQ_MAX_HZ, lo_open=True, what="[Hz]"),
        default=0.3,
        help="uncertainty [Hz] (Sect. 3.4)",
    )
    s.add_argument("--draws", type=_number(1, MAX_DRAWS, integer=True), default=1_000_000)
    s.add_argument("--per-foot", action="store_true", help="six unknowns (kh_g, C_g per foot)")
    s.add_argument("--method", choices=["mc", "mcmc"], default="mc")
    s.add_argument(
        "--parameters",
        choices=["kh_c", "E_nu"],
        default="kh_c",
        help="mcmc: sample (kh_g, C_g) or (E, nu) through Eq. 17",
    )
    s.add_argument("--radius", type=_RADIUS, default=0.03, help="foot disk radius [m] (E_nu)")
    s.add_argument("--kh-range", type=_STIFF, nargs=2, default=[1e4, 1e7], metavar=("MIN", "MAX"))
    s.add_argument("--c-range", type=_STIFF, nargs=2, default=[1e2, 1e6], metavar=("MIN", "MAX"))
    s.add_argument(
        "--kv-range",
        type=_STIFF,
        nargs=2,
        metavar=("MIN", "MAX"),
        help="also draw kv_g (default: the configuration's)",
    )
    s.add_argument(
        "--directions",
        type=_FINITE,
        nargs=2,
        metavar=("DX", "DY"),
        help="measured mode azimuths [deg from +X, modulo 180] in the order of --fx --fy; "
        "they add ((model - measured) / sigma-dir)^2 to chi2 (--method mc).  They constrain "
        "the draws where the azimuths depend on the ground: per foot (--per-foot), or with "
        "legs of different lengths; with three equal legs and the same ground under each "
        "foot the azimuths are fixed by the inertia and only test the fit",
    )
    s.add_argument(
        "--sigma-dir",
        type=_number(0, 90, lo_open=True, what="[deg]"),
        default=None,
        help="azimuth uncertainty [deg] (with --directions; default 5)",
    )
    _add_seed_arg(s)
    s.add_argument(
        "--dask",
        nargs="?",
        const="local",
        metavar="local|ADDRESS",
        help="split the draws over Dask workers (default local)",
    )
    s.add_argument("--quiet", action="store_true", help="no progress bar")
    s.add_argument("--json", action="store_true")
    s.add_argument("--plot", metavar="FILE.png", help=_PLOT_HELP)
    s.set_defaults(func=_cmd_invert, outputs={"plot": "plot"})

    s = sub.add_parser("ground", help="Poulos & Davis stiffness of a foot (Eq. 17)")
    s.add_argument(
        "--E", type=_number(0, 1e13, lo_open=True, what="[Pa]"), help="Young's modulus [Pa]"
    )
    s.add_argument(
        "--rho", type=_number(0, 1e5, lo_open=True, what="[kg/m^3]"), help="density [kg/m^3]"
    )
    s.add_argument("--vs", type=_SPEED, help="shear-wave speed [m/s]: E = 2 rho Vs^2 (1+nu)")
    s.add_argument(
        "--v-p-modulus",
        dest="vp_modulus",
        type=_SPEED,
        help="speed V with rho V^2 the P-wave modulus (the paper's 13.8-35.3 MPa)",
    )
    s.add_argument("--nu", type=_FINITE, default=0.22, help="Poisson's ratio")
    s.add_argument("--radius", type=_RADIUS, default=0.03, help="foot disk radius [m]")
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=_cmd_ground)

    s = sub.add_parser("synth-noise", help="synthetic lab record: ambient noise through the LVL")
    _add_config_args(s)
    s.add_argument(
        "--hours",
        type=_POSITIVE,
        default=1.0,
        help=f"record length [h] (default 1); at most {SYNTH_MAX_SAMPLES:.3g} samples per "
        f"channel (48 h at 200 sps; written hour by hour, about {SYNTH_BYTES_PER_SAMPLE} bytes "
        "of MiniSEED per sample)",
    )
    s.add_argument(
        "--fs", type=_number(0, FREQ_MAX_HZ, lo_open=True), default=200.0, help="sampling rate [Hz]"
    )
    s.add_argument("--rotate", type=_FINITE, default=0.0, help="test sensor rotation [deg]")
    _add_seed_arg(s)
    s.add_argument("-o", "--output", required=True, metavar="DIR")
    s.set_defaults(func=_cmd_synth_noise, outputs={"output": "dir"})

    s = sub.add_parser("resonance", help="LVL resonances from a test (and reference) record")
    s.add_argument("test", help="MiniSEED of the sensor on the LVL (or NET.STA.LOC.CHA with --sds)")
    s.add_argument("--reference", help="MiniSEED of a sensor on the ground (or NET.STA.LOC.CHA)")
    s.add_argument("--sds", type=Path, metavar="ROOT", help="read from an SDS archive")
    s.add_argument("--start", help="start time (with --sds)")
    s.add_argument("--end", help="end time (with --sds)")
    s.add_argument(
        "--window",
        type=_number(0),
        default=3600.0,
        help="window length [s] for tracking over long records",
    )
    s.add_argument("--segment", type=_POSITIVE, default=20.0, help="Welch segment [s]")
    s.add_argument("--band", type=_FREQ, nargs=2, default=[20.0, 60.0], metavar=("FMIN", "FMAX"))
    s.add_argument(
        "--inventory",
        type=Path,
        metavar="FILE.xml",
        help="StationXML: rotate raw U/V/W channels to Z/N/E (ObsPy), after dividing by each "
        "channel's sensitivity",
    )
    s.add_argument(
        "--remove-response",
        action="store_true",
        help="with --inventory: remove the whole instrument response (velocity) instead",
    )
    _add_data_arg(s)
    s.add_argument("--dask", nargs="?", const="local", metavar="local|ADDRESS")
    s.add_argument("--invert", action="store_true", help="pass the picks to the inversion")
    s.add_argument(
        "--force",
        action="store_true",
        help="pick although the resonances cannot be in the record, and invert flagged picks",
    )
    s.add_argument(
        "--draws",
        type=_number(1, MAX_DRAWS, integer=True),
        default=200_000,
        help="draws for --invert",
    )
    _add_config_args(s)
    s.add_argument("--quiet", action="store_true")
    s.add_argument("--json", action="store_true")
    s.add_argument(
        "--plot",
        metavar="FILE.png",
        help="transfer function (or PSDs) with the picks; FILE_track.png: frequency against "
        "time (" + _PLOT_HELP + ")",
    )
    s.set_defaults(func=_cmd_resonance, outputs={"plot": "plot"})

    s = sub.add_parser("hp3", help="synthetic HP3 Rayleigh waves at the LVL feet")
    s.add_argument(
        "--distance",
        type=_DISTANCE,
        default=None,
        help="source distance [m] (default 1.128, the Fig. 24 geometry)",
    )
    s.add_argument(
        "--azimuth",
        type=_FINITE,
        default=180.0,
        help="source azimuth from +X [deg] (default 180: opposite foot 1, Fig. 24)",
    )
    s.add_argument("--c", type=_SPEED, default=150.0, help="phase velocity [m/s]")
    _add_seed_arg(s)
    s.add_argument("-o", "--output", required=True, metavar="DIR")
    _add_config_args(s)
    _add_layout_arg(s)
    s.set_defaults(func=_cmd_hp3, outputs={"output": "dir"})

    s = sub.add_parser(
        "rotation",
        help="rotation and phase velocity from HP3 records or six SEIS channels",
        description="RECORDS is a directory written by `seislvl hp3` (ground motion at the "
        "feet: rotation from the feet and from the modelled six sensors), or a MiniSEED file "
        "with the six SEIS channels (VBB U/V/W at location 0x, SP1-SP3 as ?HU/?HV/?HW at "
        "6x, in m/s^2): Eq. 22 is inverted with the layout and the rotation rates can be "
        "written with -o. Example: seislvl rotation DIR/six_sensors.mseed -o rot.mseed",
    )
    s.add_argument("records", type=Path, help="`seislvl hp3` directory or six-channel MiniSEED")
    s.add_argument("--band", type=_FREQ, nargs=2, default=[30.0, 40.0], metavar=("FMIN", "FMAX"))
    s.add_argument(
        "--no-correction", action="store_true", help="no 1/sqrt(r) geometric-spreading correction"
    )
    s.add_argument(
        "--inventory",
        type=Path,
        metavar="FILE.xml",
        help="StationXML: take the VBB U/V/W azimuths and dips from it (Eq. 22 inverted with them)",
    )
    s.add_argument(
        "--x-azimuth", type=_FINITE, default=0.0, help="geographic azimuth of the LVL +X axis [deg]"
    )
    s.add_argument(
        "--source-azimuth",
        type=_FINITE,
        default=180.0,
        help="six-channel records: source azimuth from +X [deg], for the transverse axis "
        "(default 180, HP3 in the Fig. 24 geometry)",
    )
    s.add_argument(
        "-o",
        "--output",
        metavar="ROT.mseed",
        help="six-channel records: write the rotation rates (?J1, ?J2, ?JZ) as MiniSEED",
    )
    s.add_argument(
        "--frame",
        choices=("platform", "ground"),
        default="platform",
        help="which rotation -o writes: the platform's (Eq. 22 inverted) or the ground's "
        "(the LVL's mechanical response of the configuration removed); default platform",
    )
    _add_data_arg(s)
    _add_config_args(s)
    _add_layout_arg(s)
    s.add_argument("--json", action="store_true")
    s.add_argument("--plot", metavar="FILE.png", help=_PLOT_HELP)
    s.set_defaults(func=_cmd_rotation, outputs={"output": "file", "plot": "plot"})

    s = sub.add_parser("calibration", help="calibration-error Monte Carlo (Table 3)")
    s.add_argument("--draws", type=_number(1, MAX_CALIBRATION_DRAWS, integer=True), default=200)
    s.add_argument(
        "--distance",
        type=_DISTANCE,
        default=None,
        help="HP3 distance [m] (default 1.128, the Fig. 24 geometry)",
    )
    _add_seed_arg(s)
    _add_config_args(s)
    _add_layout_arg(s)
    s.add_argument("--json", action="store_true")
    s.add_argument("--plot", metavar="FILE.png", help=_PLOT_HELP)
    s.set_defaults(func=_cmd_calibration, outputs={"plot": "plot"})

    s = sub.add_parser(
        "layout",
        help="the six-sensor layout: positions, axes, sources, lever arms; write it as TOML",
        description="Print the sensor layout (default, or --layout FILE) with the source of "
        "every number, the lever arm of the six-sensor inversion about each axis and "
        "cond(T); -o writes it as TOML to edit and pass back with --layout. "
        "Example: seislvl layout -o my_layout.toml",
    )
    _add_layout_arg(s)
    s.add_argument("-o", "--output", metavar="FILE.toml", help="write the layout")
    s.add_argument("--json", action="store_true", help="print the layout as JSON")
    s.set_defaults(func=_cmd_layout, outputs={"output": "file"})

    s = sub.add_parser("fetch", help="download InSight metadata (and waveforms) over FDSN")
    s.add_argument("--network", default="XB")
    s.add_argument("--station", default="ELYSE")
    s.add_argument("--location", default="03")
    s.add_argument("--channel", default="BH?", help="channel code, wildcards allowed")
    s.add_argument("--data-centre", default="IPGP", help="FDSN data centre (IPGP, IRIS or a URL)")
    s.add_argument(
        "--timeout", type=_number(0, 3600, lo_open=True), default=60.0, help="seconds per request"
    )
    s.add_argument("--start", help="also fetch raw waveforms from this time (with --end)")
    s.add_argument("--end", help="end time of the waveforms")
    s.add_argument("-o", "--output", required=True, metavar="DIR")
    s.set_defaults(func=_cmd_fetch, outputs={"output": "dir"})

    s = sub.add_parser("reproduce", help="regenerate the paper's results as a report")
    s.add_argument("-o", "--output", default="seislvl-report", metavar="DIR")
    s.add_argument("--quick", action="store_true", help="coarser sweeps")
    _add_data_arg(s)
    s.set_defaults(func=_cmd_reproduce, outputs={"output": "dir"})
    return p


_OPTION = {"plot": "--plot", "csv": "--csv", "output": "--output"}


def _check_outputs(args: argparse.Namespace) -> None:
    """Check every output path of the command before anything is computed (and make the
    checked ones :class:`~pathlib.Path`)."""
    for name, kind in getattr(args, "outputs", {}).items():
        value = getattr(args, name, None)
        if value is None:
            continue
        field = _OPTION[name]
        if kind == "plot":
            path = check_plot_path(value, field)
        elif kind == "file":
            path = check_output_path(value, field)
        else:
            path = check_output_dir(value, field)
        setattr(args, name, path)


def _error_line(exc: BaseException) -> str:
    """One line for an error that ends the command."""
    if isinstance(exc, SeislvlError):
        text = str(exc)
    elif isinstance(exc, OSError):
        where = exc.filename if exc.filename is not None else "file"
        text = f"{where}: {exc.strerror or exc}"
        if exc.filename2 is not None:
            text = f"{where} -> {exc.filename2}: {exc.strerror or exc}"
    elif isinstance(exc, UnicodeDecodeError):
        text = f"input text: not UTF-8 ({exc.reason} at byte {exc.start})"
    elif isinstance(exc, MemoryError):
        text = f"not enough memory ({exc or 'allocation failed'}); ask for fewer points or draws"
    elif isinstance(exc, np.linalg.LinAlgError):
        text = f"numerical failure ({exc}); the configuration is probably out of its range"
    else:
        text = f"{type(exc).__name__}: {exc}"
    return "seislvl: error: " + " ".join(text.split())


def _show(caught: list[warnings.WarningMessage]) -> None:
    """Print the warnings a successful command raised, once each, on standard error."""
    seen = set()
    for w in caught:
        text = warnings.formatwarning(w.message, w.category, w.filename, w.lineno, w.line)
        if text not in seen:
            seen.add(text)
            sys.stderr.write(text)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code.

    0 on success and 2 for invalid input, a file that cannot be read or written, text that
    is not UTF-8, a numerical failure or lack of memory: one line ``seislvl: error: ...``
    on standard error, never a traceback.  Warnings are shown only when the command
    succeeds.
    """
    arguments = sys.argv[1:] if argv is None else list(argv)
    if not arguments:  # bare `seislvl`: the commands, then the one-line error
        _parser().print_help()
        print(
            "seislvl: error: a command is required (listed above; seislvl COMMAND -h)",
            file=sys.stderr,
        )
        return 2
    with warnings.catch_warnings(record=True) as caught:
        try:
            args = _parser().parse_args(arguments)
            _check_outputs(args)
            with np.errstate(over="warn", invalid="warn", divide="warn"):
                code = args.func(args)
        except BrokenPipeError:  # output piped into `head` and friends
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return 0
        except KeyboardInterrupt:
            print("seislvl: interrupted", file=sys.stderr)
            return 130
        except (
            SeislvlError,
            OSError,
            UnicodeError,
            MemoryError,
            np.linalg.LinAlgError,
            ValueError,
            ArithmeticError,
        ) as exc:
            print(_error_line(exc), file=sys.stderr)
            return 2
        except Exception as exc:  # a bug: still one line, with its own exit code
            print(
                f"seislvl: internal error: {type(exc).__name__}: {' '.join(str(exc).split())} "
                "(please report it with the command line)",
                file=sys.stderr,
            )
            return 1
    if code == 0:
        _show(caught)
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
