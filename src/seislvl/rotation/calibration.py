"""Calibration errors of the six sensors (Sect. 5.2, Table 3, Figs. 24-26).

:func:`calibration_monte_carlo` draws Table 3's calibration errors at random
(:func:`perturb_layout`), applies the perturbed transfer matrix to the true LVL motion and
inverts it with the nominal one: error spectra, RMS error ratios and phase-velocity
histograms (Figs. 24-26), plus a one-at-a-time analysis naming the largest error sources.
:func:`layout_sensitivity` repeats it for layout variants (the unstated quantities of the
default layout).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from seislvl.canvas import Plot, returns_plot
from seislvl.defaults import CALIBRATION_BANDS_HZ, CALIBRATION_DRAWS, MAX_LAYOUT_CONDITION
from seislvl.dsp import fft_apply, integrate, rfft_grid
from seislvl.errors import ConfigError
from seislvl.frames import rotation_about_vertical
from seislvl.frequency import (
    Sensor,
    SensorLayout,
    condition_number,
    default_layout,
    frequency_response,
    transfer_matrix,
)
from seislvl.model import LVLConfig
from seislvl.progress import progress_bar
from seislvl.rotation.feet import transverse_axis
from seislvl.rotation.ground_frame import platform_rigid_response, solve_rigid
from seislvl.rotation.hp3 import HP3Record, check_feet
from seislvl.rotation.phase_velocity import band_pass, fit_phase_velocity
from seislvl.rotation.six_sensors import MIN_INVERSION_FREQ_HZ, decimate_records, through_feet

__all__ = [
    "CALIBRATION_ERRORS",
    "KEPT_TRACES",
    "MAX_LAYOUT_CONDITION",
    "CalibrationResult",
    "calibration_monte_carlo",
    "perturb_layout",
]

#: Table 3 (one standard deviation): positions [m], azimuth and dip [deg], gain and VBB
#: rotation sensitivity [fraction].
CALIBRATION_ERRORS = {
    "vbb_position_m": 500e-6,
    "sp_position_m": 250e-6,
    "vbb_azimuth_deg": 0.05,
    "sp_azimuth_deg": 0.05,
    "vbb_dip_deg": 0.1,
    "sp_dip_deg": 0.05,
    "vbb_gain": 0.0025,
    "sp_gain": 0.0025,
    "vbb_rotation_sensitivity": 0.05,
}

#: Estimated traces of this many draws are kept for Fig. 25.
KEPT_TRACES = 20

_QUANTITIES = ("vertical acceleration", "transverse rotation", "vertical rotation")


def perturb_layout(
    layout: SensorLayout,
    rng: np.random.Generator,
    *,
    errors: Mapping[str, float] | None = None,
) -> SensorLayout:
    """One random draw of the calibration errors applied to a layout (Table 3).

    For each sensor (``vbb_*`` for the pendulums, ``sp_*`` for the others), in this order:
    the position moves by a normal draw per axis, the axis turns about the vertical by the
    azimuth error (:func:`seislvl.frames.rotation_about_vertical`) and then about the
    horizontal perpendicular to it by the dip error (a vertical axis tilts about X), the
    gain and the VBB's Eq. 31 ratio scale by one plus their relative errors.

    Parameters
    ----------
    layout
        The nominal six sensors.
    rng
        Source of the draws.
    errors
        One standard deviation per error name (:data:`CALIBRATION_ERRORS`, the default);
        a missing name is no error.
    """
    errors = CALIBRATION_ERRORS if errors is None else errors
    sensors = []
    for s in layout.sensors:
        kind = "vbb" if s.is_pendulum else "sp"
        pos = np.array(s.position_m) + rng.normal(0, errors.get(f"{kind}_position_m", 0.0), 3)
        daz_deg = float(rng.normal(0, errors.get(f"{kind}_azimuth_deg", 0.0)))
        n = rotation_about_vertical(daz_deg) @ np.array(s.axis, dtype=float)
        ddip = math.radians(rng.normal(0, errors.get(f"{kind}_dip_deg", 0.0)))
        h = np.cross([0.0, 0.0, 1.0], n)
        if np.linalg.norm(h) < 1e-9:  # vertical sensor: tilt about an arbitrary horizontal
            h = np.array([1.0, 0.0, 0.0])
        n = Rotation.from_rotvec(ddip * h / np.linalg.norm(h)).apply(n)
        gain = s.gain * (1 + rng.normal(0, errors.get(f"{kind}_gain", 0.0)))
        ratio = s.inertia_ratio * (
            1 + rng.normal(0, errors.get("vbb_rotation_sensitivity", 0.0)) if s.is_pendulum else 1.0
        )
        sensors.append(Sensor(s.name, tuple(pos), tuple(n), ratio, s.arm_m, gain))
    return dataclasses.replace(layout, sensors=tuple(sensors))


@dataclass(frozen=True)
class CalibrationResult:
    """Calibration-error Monte Carlo (Table 3, Figs. 24-26).

    The three quantities, in this order everywhere: the vertical acceleration at the LVL
    centre [m/s^2], the rotation rate about the transverse axis and about the vertical
    [rad/s].

    Attributes
    ----------
    freq_hz
        (n_freq,) of the error spectra.
    signal_spectrum
        (3, n_freq) amplitude spectra of the three quantities.
    error_spectra
        (n_draws, 3, n_freq) amplitude spectra of their errors.
    rms_ratio
        ``{band: (n_draws, 3)}`` RMS error / RMS signal, band-passed like the phase-velocity
        fits; the vertical rotation's error is divided by the transverse rotation's RMS
        (a Rayleigh wave hardly rotates about the vertical, so its own RMS is near zero).
    phase_velocity
        ``{band: (n_draws,) fitted c}`` for each band: Eq. 20 on the estimated platform
        motion, as the paper does.
    one_at_a_time
        ``{error name: (3,) median RMS ratio}`` in the first band with only that error on.
    nominal_phase_velocity
        ``{band: c}`` fitted on the true LVL motion (no calibration error): where the
        histograms centre.
    true_phase_velocity
        Phase velocity of the wavefield (NaN when it is a function of frequency).
    fs_hz
        Rate of ``truth`` and ``traces`` (100 sps after decimation).
    truth
        (3, n) the true quantities.
    traces
        (n_kept, 3, n) the estimated quantities of the first draws (Fig. 25).
    phase_velocity_ground, nominal_phase_velocity_ground
        The same with the LVL's mechanical response removed from each estimate
        (:mod:`seislvl.rotation.ground_frame`): Eq. 20 on the ground's rigid-body motion.
    one_at_a_time_by_band
        ``{error name: {band: (3,) median RMS ratio}}``: :attr:`one_at_a_time` in every band.
    """

    freq_hz: NDArray
    signal_spectrum: NDArray
    error_spectra: NDArray
    rms_ratio: dict[tuple[float, float], NDArray]
    phase_velocity: dict[tuple[float, float], NDArray]
    one_at_a_time: dict[str, NDArray]
    nominal_phase_velocity: dict[tuple[float, float], float]
    true_phase_velocity: float
    fs_hz: float
    truth: NDArray
    traces: NDArray
    phase_velocity_ground: dict[tuple[float, float], NDArray]
    nominal_phase_velocity_ground: dict[tuple[float, float], float]
    one_at_a_time_by_band: dict[str, dict[tuple[float, float], NDArray]]

    def rotation_per_acceleration(self) -> dict[tuple[float, float], float]:
        """RMS angular acceleration about the transverse axis per RMS vertical acceleration of
        the true motion, band-passed like :attr:`rms_ratio`, per band [rad/m]: how much the
        errors that act through the platform's rotation (sensor positions, the VBB rotation
        sensitivity of Eq. 31) weigh against the vertical acceleration."""
        alpha = np.gradient(self.truth[1], 1.0 / self.fs_hz)
        out = {}
        for b in self.rms_ratio:
            a = band_pass(np.array([alpha, self.truth[0]]), self.fs_hz, b)
            out[b] = float(np.sqrt((a[0] ** 2).sum() / (a[1] ** 2).sum()))
        return out

    def largest_error_sources(self, k: int = 3) -> list[str]:
        """The ``k`` error types with the largest rotation RMS ratio alone (first band)."""
        return sorted(self.one_at_a_time, key=lambda e: -self.one_at_a_time[e][1])[:k]

    def summary(self) -> dict[str, Any]:
        """JSON-ready: medians and 95th percentiles of the RMS ratios, the phase-velocity
        percentiles (also relative to the true velocity) and the largest error sources.
        The same as :meth:`to_dict`."""

        def pv(v: NDArray, nominal: float) -> dict[str, Any]:
            p5, p50, p95 = (float(x) for x in np.percentile(v, [5, 50, 95]))
            true = self.true_phase_velocity
            rel = [p5 / true - 1, p95 / true - 1] if math.isfinite(true) else [None, None]
            return {
                "median": p50,
                "p5": p5,
                "p95": p95,
                "nominal": nominal,
                "true": true if math.isfinite(true) else None,
                "p5_p95_relative_to_true": rel,
                "p5_p95_relative_to_nominal": [p5 / nominal - 1, p95 / nominal - 1],
            }

        def per_band(stat: Any) -> dict[str, list[float]]:
            return {f"{b[0]:g}-{b[1]:g} Hz": stat(v).tolist() for b, v in self.rms_ratio.items()}

        return {
            "quantities": list(_QUANTITIES),
            "draws": int(self.error_spectra.shape[0]),
            "fs_hz": float(self.fs_hz),
            "rms_ratio_median": per_band(lambda v: np.median(v, axis=0)),
            "rms_ratio_p95": per_band(lambda v: np.percentile(v, 95, axis=0)),
            "phase_velocity": {
                f"{b[0]:g}-{b[1]:g} Hz": pv(v, self.nominal_phase_velocity[b])
                for b, v in self.phase_velocity.items()
            },
            "phase_velocity_ground": {
                f"{b[0]:g}-{b[1]:g} Hz": pv(v, self.nominal_phase_velocity_ground[b])
                for b, v in self.phase_velocity_ground.items()
            },
            "one_at_a_time": {k: v.tolist() for k, v in self.one_at_a_time.items()},
            "one_at_a_time_by_band": {
                k: {f"{b[0]:g}-{b[1]:g} Hz": x.tolist() for b, x in v.items()}
                for k, v in self.one_at_a_time_by_band.items()
            },
            "largest_error_sources": self.largest_error_sources(),
        }

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (:meth:`summary`; no spectra, no traces)."""
        return self.summary()

    def format_text(self) -> str:
        """The median RMS errors per band, the phase-velocity percentiles on the platform
        and the ground frame, and the largest error sources."""
        s = self.summary()
        lines = [f"calibration errors (Table 3), {s['draws']} draws at {self.fs_hz:g} sps"]
        for band, (acc, rot, rot_z) in s["rms_ratio_median"].items():
            lines.append(
                f"{band}: median RMS error, vertical acceleration {100 * acc:.2f} %, transverse "
                f"rotation {100 * rot:.1f} %, vertical rotation {100 * rot_z:.1f} % (of the "
                "transverse rotation)"
            )
        for key, frame in (("phase_velocity", "platform"), ("phase_velocity_ground", "ground")):
            for band, v in s[key].items():
                true = "" if v["true"] is None else f" (true {v['true']:g} m/s)"
                lines.append(
                    f"{band}: phase velocity ({frame} motion) p5-p50-p95 {v['p5']:.1f} / "
                    f"{v['median']:.1f} / {v['p95']:.1f} m/s, without calibration errors "
                    f"{v['nominal']:.1f} m/s{true}"
                )
        lines.append("largest rotation error sources: " + ", ".join(s["largest_error_sources"]))
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(
        self, ax: Any = None, *, band: tuple[float, float] | None = None, frame: str = "platform"
    ) -> Plot:
        """Fig. 26, one panel: the phase velocities of one band (default the first)
        (:func:`seislvl.plotting.plot_phase_velocity_histogram`); returns the Plot."""
        from seislvl.plotting import plot_phase_velocity_histogram

        band = next(iter(self.phase_velocity)) if band is None else band
        return plot_phase_velocity_histogram(self, band, ax=ax, frame=frame)


def _validated_bands(phase_bands: Sequence[tuple[float, float]], fs: float) -> list:
    bands = [(float(lo), float(hi)) for lo, hi in phase_bands]
    if not bands:
        raise ConfigError("phase_bands", phase_bands, "at least one (low, high) band")
    for b in bands:
        if not (0 < b[0] < b[1] < fs / 2):
            raise ConfigError("phase_bands", b, f"0 < low < high < {fs / 2:g} Hz")
    return bands


def calibration_monte_carlo(
    config: LVLConfig,
    record: HP3Record,
    *,
    layout: SensorLayout | None = None,
    draws: int = CALIBRATION_DRAWS,
    seed: int | None = 0,
    errors: Mapping[str, float] | None = None,
    phase_bands: Sequence[tuple[float, float]] = CALIBRATION_BANDS_HZ,
    one_at_a_time_draws: int = 40,
    min_freq_hz: float = MIN_INVERSION_FREQ_HZ,
    progress: bool | None = None,
    force: bool = False,
) -> CalibrationResult:
    """Monte Carlo of Table 3's calibration errors on the recovery of LVL motion.

    The true sensor outputs come from a perturbed layout (:func:`perturb_layout`), inverted
    with the nominal transfer matrix, at 100 sps after decimation, as recorded.  Frequencies
    below ``min_freq_hz`` (the VBB gravity term makes the matrix singular there) are left out
    of the inversion and of the errors.  The seed defaults to 0.

    Each estimate gives two phase velocities per band: Eq. 20 on the platform motion (the
    paper's) and on the ground's rigid-body motion after removing the LVL's response with
    the nominal ``config`` (:func:`seislvl.rotation.ground_frame.solve_rigid`).

    Parameters
    ----------
    config : LVLConfig
        The LVL configuration driven at its feet.
    record : HP3Record
        Ground displacement under the feet [m].
    layout : SensorLayout, optional
        Nominal sensors (default :func:`seislvl.frequency.default_layout`).
    draws, seed : int
        Draws of all errors together (default 200) and their seed.
    errors : mapping of str to float, optional
        Standard deviations by name (:data:`CALIBRATION_ERRORS`, Table 3: m, deg, fractions).
    phase_bands : sequence of tuple of float
        Bands of the Eq. 20 fits [Hz] (default 10-20 and 30-40 Hz).
    one_at_a_time_draws : int, default 40
        Draws of each error alone.
    min_freq_hz : float
        Lowest frequency inverted [Hz] (:data:`MIN_INVERSION_FREQ_HZ`).
    progress : bool or None, optional
        Progress bar of the draws (:func:`seislvl.progress.progress_bar`).
    force : bool, default False
        Run a layout whose 6 x 6 matrix has a condition number above
        :data:`MAX_LAYOUT_CONDITION` at 15 Hz (refused otherwise: its errors are meaningless).

    Returns
    -------
    CalibrationResult
        The errors of the recovered motion and the phase velocities per band and draw.

    Raises
    ------
    ConfigError
        For ``draws < 1``, a band or ``min_freq_hz`` out of range, a record whose rate is
        not a multiple of 100 sps (above it), or whose feet are not the configuration's
        (:func:`~seislvl.rotation.hp3.check_feet`).
    """
    check_feet(config, record.feet_xy)
    layout = default_layout() if layout is None else layout
    cond = float(condition_number(transfer_matrix(layout, [15.0]))[0])
    if not (cond <= MAX_LAYOUT_CONDITION or force):
        raise ConfigError(
            "layout", f"cond(T) {cond:.3g} at 15 Hz", f"<= {MAX_LAYOUT_CONDITION:g} (the "
            "inversion would amplify the sensor errors that much; force=True / --force runs it)",
        )  # fmt: skip
    errors = dict(CALIBRATION_ERRORS if errors is None else errors)
    if not (isinstance(draws, int | np.integer) and draws >= 1):
        raise ConfigError("draws", draws, "an integer >= 1")
    if not (isinstance(one_at_a_time_draws, int | np.integer) and one_at_a_time_draws >= 1):
        raise ConfigError("one_at_a_time_draws", one_at_a_time_draws, "an integer >= 1")
    rng = np.random.default_rng(seed)
    # true LVL motion (a, angular acceleration) from the model, then decimated as recorded
    x_true = through_feet(record, lambda f: frequency_response(config, f, inputs="feet").values)
    x_true, fs = decimate_records(x_true, record.fs_hz, 100.0 if record.fs_hz > 100 else None)
    if not (math.isfinite(min_freq_hz) and 0 < min_freq_hz < fs / 2):
        raise ConfigError("min_freq_hz", min_freq_hz, f"0 < value < {fs / 2:g} Hz")
    bands = _validated_bands(phase_bands, fs)
    nfft, ff = rfft_grid(x_true.shape[-1], fs)
    keep = ff >= min_freq_hz
    t_nom = np.moveaxis(transfer_matrix(layout, ff[keep]), -1, 0)
    h_rigid = platform_rigid_response(config, ff[keep], feet_xy=record.feet_xy).values
    tvec = transverse_axis(record)

    def solved(t_true: NDArray | None) -> Any:
        """``fft_apply`` response: the estimate (nominal inversion of the perturbed outputs;
        the truth for None) and its ground motion, (2, 6, n_freq), zero below the band."""

        def response(f: NDArray, spectrum: NDArray) -> NDArray:
            x = np.zeros_like(spectrum)
            x[:, keep] = spectrum[:, keep]
            if t_true is not None:
                y = np.einsum("fij,jf->if", t_true, spectrum[:, keep])
                x[:, keep] = np.linalg.solve(t_nom, y.T[..., None])[..., 0].T
            g = np.zeros_like(spectrum)
            g[:, keep] = solve_rigid(h_rigid, x[:, keep])[0]
            return np.stack([x, g])

        return response

    def quantities(x_t: NDArray) -> NDArray:
        rate = integrate(x_t[3:], fs)
        return np.array([x_t[2], tvec @ rate, rate[2]])

    truth6, truth_ground6 = fft_apply(x_true, fs, solved(None))
    truth, g_truth = quantities(truth6), quantities(truth_ground6)

    def spec(v: NDArray) -> NDArray:
        """Amplitude spectra on the padded grid of :func:`seislvl.dsp.rfft_grid`."""
        return np.abs(np.fft.rfft(v, nfft, axis=-1))

    signal = spec(truth)
    den = {b: band_pass(truth, fs, b) for b in bands}
    for d in den.values():
        d[2] = d[1]  # a Rayleigh wave hardly rotates about the vertical: compare with Omega_t

    def one_draw(err: dict[str, float], bar: Any) -> tuple[NDArray, dict, NDArray, NDArray]:
        bar.update(1)
        lay = perturb_layout(layout, rng, errors=err)
        t_true = np.moveaxis(transfer_matrix(lay, ff[keep]), -1, 0)
        est6, ground6 = fft_apply(x_true, fs, solved(t_true))
        est = quantities(est6)
        ratios = {}
        for b in bands:
            num = band_pass(est - truth, fs, b)
            ratios[b] = np.sqrt((num**2).sum(axis=1) / (den[b] ** 2).sum(axis=1))
        return spec(est - truth), ratios, est, quantities(ground6)

    err_spectra, kept = [], []
    rms: dict[tuple[float, float], list] = {b: [] for b in bands}
    fits: dict[tuple[float, float], list] = {b: [] for b in bands}
    fits_ground: dict[tuple[float, float], list] = {b: [] for b in bands}
    bar = progress_bar(total=draws + len(errors) * one_at_a_time_draws, progress=progress,
                       desc="calibration draws")  # fmt: skip
    for k in range(draws):
        e, r, est, est_ground = one_draw(errors, bar)
        err_spectra.append(e)
        if k < KEPT_TRACES:
            kept.append(est)
        for b in bands:
            rms[b].append(r[b])
            fits[b].append(fit_phase_velocity(est[1], est[0], fs, band_hz=b).c_m_s)
            fits_ground[b].append(
                fit_phase_velocity(est_ground[1], est_ground[0], fs, band_hz=b).c_m_s
            )
    single, single_by_band = {}, {}
    for name in errors:
        only = {k: (v if k == name else 0.0) for k, v in errors.items()}
        runs = [one_draw(only, bar)[1] for _ in range(one_at_a_time_draws)]
        single_by_band[name] = {b: np.median([r[b] for r in runs], axis=0) for b in bands}
        single[name] = single_by_band[name][bands[0]]
    bar.close()
    nominal = {b: fit_phase_velocity(truth[1], truth[0], fs, band_hz=b).c_m_s for b in bands}
    nominal_ground = {
        b: fit_phase_velocity(g_truth[1], g_truth[0], fs, band_hz=b).c_m_s for b in bands
    }
    c = record.phase_velocity
    return CalibrationResult(
        ff,
        signal,
        np.array(err_spectra),
        {b: np.array(v) for b, v in rms.items()},
        {b: np.array(v) for b, v in fits.items()},
        single,
        nominal,
        float(c) if not callable(c) else math.nan,
        float(fs),
        truth,
        np.array(kept),
        {b: np.array(v) for b, v in fits_ground.items()},
        nominal_ground,
        single_by_band,
    )
