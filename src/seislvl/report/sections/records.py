"""Report section on measuring the resonances in records (Sects. 3.3-3.4, Fig. 8): synthetic
lab hours, transfer-function and PSD picks, and their differences window by window.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from seislvl.errors import DataError
from seislvl.model import eigenmodes, get_preset
from seislvl.plotting import plot_relative_transfer
from seislvl.plotting.records import PHASE_MIN_COHERENCE
from seislvl.records import (
    pick_from_psd,
    pick_from_transfer,
    relative_transfer,
    synthetic_lab_record,
    track_resonances,
)
from seislvl.report.figures import histogram_figure
from seislvl.report.published import paper_value, statement
from seislvl.report.results import Context, SectionResult

__all__ = ["LAB_RECORDS", "lab_hour", "resonance_section"]

#: The campaign of each synthetic measurement: the paper's sampling rate (MPS, Sect. 3.3.1;
#: the CNES sand box, Sect. 3.3.2).
_CAMPAIGN = {"fig13": ("MPS", "sect331"), "fig14": ("CNES sand", "sect332")}
#: The synthetic measurements: preset -> (sampling rate [Hz] as in the paper's campaign, the
#: test sensor's misalignment [deg], chosen to exercise the rotation search).
LAB_RECORDS = {
    "fig13": (float(paper_value("sect331.sampling_rate_hz").value), 12.0),  # type: ignore[arg-type]
    "fig14": (float(paper_value("sect332.sampling_rate_hz").value), -25.0),  # type: ignore[arg-type]
}


def lab_hour(name: str, seed: int) -> tuple[Any, Any]:
    """One synthetic lab hour of ``name`` (:data:`LAB_RECORDS`) as ObsPy Streams (test on the
    platform, reference on the ground), from :func:`seislvl.records.synthetic_lab_record`."""
    fs, rotate = LAB_RECORDS[name]
    rec = synthetic_lab_record(
        get_preset(name).config, hours=1.0, fs_hz=fs, rotate_deg=rotate, seed=seed
    )
    return rec.test, rec.reference


def _window_picks(part: Any) -> np.ndarray:
    """TF picks of one part of a record, NaN where it cannot be picked or is flagged."""
    try:
        p = pick_from_transfer(part)
    except DataError:  # a quiet or incoherent part; bad settings are not caught
        return np.full(2, np.nan)
    return np.full(2, np.nan) if p.flagged else p.freq_hz


def _fmt(p: Any) -> str:
    return (
        "/".join(f"{f:.2f}" for f in p.freq_hz)
        + " +- "
        + "/".join(f"{u:.2f}" for u in p.uncertainty_hz)
    )


def resonance_section(ctx: Context) -> SectionResult:
    """Sects. 3.3-3.4: synthetic lab hours, picks against the model, the Fig. 8 histogram."""
    sec = SectionResult(
        "resonance", "Sects. 3.3-3.4: measuring the resonances (synthetic lab records)"
    )
    hours = ctx.settings.record_hours
    rows, results, diffs, origin = [], {}, [], []
    window_s = math.nan
    for name, (fs, rot) in LAB_RECORDS.items():
        model = eigenmodes(get_preset(name).config).horizontal_frequencies_hz
        for hour in range(hours):
            test, ref = lab_hour(name, seed=7 + hour)
            tf = relative_transfer(test, ref)
            angle = tf.rotation_deg
            tf_picks = pick_from_transfer(tf)
            psd_picks = pick_from_psd(test)
            window_s = test[0].stats.npts / fs / max(len(tf.parts), 1)
            tf_win = np.array([_window_picks(p) for p in tf.parts])
            psd_win = track_resonances(test, window_s=window_s, progress=False).freq_hz
            d = (psd_win[: len(tf_win)] - tf_win).ravel()
            diffs.append(d[np.isfinite(d)])
            origin += [name] * diffs[-1].size
            if hour == 0:
                results[name] = {
                    "model_hz": model,
                    "tf_hz": tf_picks.freq_hz,
                    "tf_uncertainty_hz": tf_picks.uncertainty_hz,
                    "psd_hz": psd_picks.freq_hz,
                    "psd_uncertainty_hz": psd_picks.uncertainty_hz,
                    "rotation_true_deg": rot,
                    "rotation_found_deg": angle,
                    "fs_hz": fs,
                }
                rows.append(
                    [
                        name,
                        fs,
                        f"{model[0]:.2f}/{model[1]:.2f}",
                        _fmt(tf_picks),
                        _fmt(psd_picks),
                        rot,
                        angle,
                    ]
                )
                if name == "fig14":
                    sec.figure(
                        "sect33_relative_tf.png",
                        "Synthetic lab hour (fig14): gain, phase (drawn where the coherence is "
                        f"at least {PHASE_MIN_COHERENCE:g}), coherence and picks",
                        plot_relative_transfer,
                        tf,
                        tf_picks,
                    )
    d = np.concatenate(diffs)
    limit = float(paper_value("fig8.psd_minus_tf_max_hz").value)  # type: ignore[arg-type]
    worst = float(np.abs(d).max()) if d.size else math.nan
    sec.results["resonance_measurement"] = {
        **results,
        "record_hours_per_preset": hours,
        "window_s": window_s,
        "psd_minus_tf_hz": d,
        "max_abs_diff_hz": worst,
    }
    campaigns = "; ".join(
        f"{_CAMPAIGN[n][0]} {fs:g} sps, {paper_value(_CAMPAIGN[n][1] + '.sampling_rate_hz').source}"
        for n, (fs, _) in LAB_RECORDS.items()
    )
    sec.text(
        f"{hours} synthetic hour(s) per preset, sampled as in the paper's campaigns "
        f"({campaigns}): coloured ground noise, the "
        "model's transfer function to a test sensor on the platform rotated by a known angle, "
        "independent self-noise on both sensors. Each hour gives the transfer-function and PSD "
        "picks below (+- their stated uncertainty: resolution and scatter of the sub-windows); "
        f"the histogram compares the two in each {window_s / 60:.0f}-minute window of every "
        "hour (the transfer function of each window is the hour's own sub-window estimate). The "
        f"paper found PSD and transfer-function peaks within {limit:g} Hz (Fig. 8); here over "
        f"{d.size} window picks the largest difference is {worst:.2f} Hz."
    )
    sec.table(
        [
            "preset",
            "sps",
            "model [Hz]",
            "TF picks [Hz]",
            "PSD picks [Hz]",
            "rotation [deg]",
            "found [deg]",
        ],
        rows,
    )

    def why() -> str:
        over = np.abs(d) > limit
        by = {
            n: int(sum(o for o, m in zip(over, origin, strict=True) if m == n)) for n in LAB_RECORDS
        }
        at = origin[int(np.argmax(np.abs(d)))]
        return (
            f"{int(over.sum())} of {d.size} window differences exceed {limit:g} Hz ("
            + ", ".join(f"{n}: {k}" for n, k in by.items())
            + f"); the largest, {worst:.2f} Hz, is in the {at} records, over windows of "
            f"{window_s / 60:.0f} min"
        )

    sec.check(
        statement("fig8.agreement"),
        worst <= limit,
        f"largest |PSD - TF| over {d.size} window picks: {worst:.2f} Hz",
        why,
    )
    sec.figure(
        "fig8_psd_vs_tf.png",
        "Fig. 8 analogue: PSD vs transfer-function picks",
        histogram_figure,
        d,
        limit,
    )
    return sec
