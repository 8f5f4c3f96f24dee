"""An independent synthetic lab record for the records tests (Sects. 3.3-3.4, Fig. 8).

Nothing here comes from seislvl: the record is built with NumPy, SciPy and ObsPy only, so
that a convention shared by the package's own generator and its analysis (a rotation sign,
an FFT or cross-spectrum convention) cannot cancel out.

The physical set-up is the paper's lab measurement reduced to its two horizontal modes:

* the ground moves with three independent components of coloured Gaussian noise (first
  order low-pass of seeded white noise, ``scipy.signal.lfilter``), recorded by a reference
  sensor whose axes are the lab frame X, Y, Z (Z up);
* the platform is two damped single-degree-of-freedom resonators, natural frequencies
  ``f1``, ``f2`` and quality factor ``Q``, along two perpendicular principal axes: mode 1
  along the unit vector ``(cos a, sin a)`` of the lab frame (``a`` anticlockwise from +X
  towards +Y, seen from above), mode 2 along ``(-sin a, cos a)``; each is driven through
  its base, ``m x'' + c (x' - g') + k (x - g) = 0``, and vertically the platform follows
  the ground;
* the test sensor on the platform is turned about the vertical: its component 1 lies along
  ``(cos t, sin t)`` and component 2 along ``(-sin t, cos t)``, so that it reads the
  platform motion projected on these two unit vectors;
* both sensors add independent white self-noise.

Each resonator is integrated exactly for a ground motion that is linear between samples
(``scipy.signal.cont2discrete`` with ``method="foh"``, what ``scipy.signal.lsim`` does)
at ``OVERSAMPLE`` times the output rate, and reference and test are then decimated by the
same FIR filter (``scipy.signal.resample_poly``), which cancels in their ratio.  The
remaining difference between the sampled and the continuous transfer function is the
hold's droop, ``1 - (pi f / fs_internal)^2 / 3``: 1.4e-3 at 40 Hz, 8e-5 at 10 Hz.

The channels follow the layout the package's record functions read: network ``XX``,
stations ``LVL`` (test) and ``REF`` (reference), location ``00``, channels ``HH1``,
``HH2``, ``HHZ``, 200 samples per second, the same start time and length.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import obspy
import scipy.signal
from numpy.typing import NDArray

#: Output sampling rate [Hz] (the lab's 200 sps, Sect. 3.3).
FS_HZ = 200.0
#: Internal rate of the integration, as a multiple of the output rate.
OVERSAMPLE = 10
#: Corner of the ground noise's first-order colouring [Hz].
CORNER_HZ = 1.0
#: Lead-in integrated and discarded, so that the filters start in their steady state [s]
#: (the colouring decays in 1 / (2 pi corner) = 0.16 s, a resonator in Q / (pi f) ~ 0.2 s).
LEAD_S = 10.0
#: Taps of the decimation filter (Kaiser window, cut-off 80 Hz at the internal rate).
DECIMATION_TAPS = 301
DECIMATION_CUTOFF_HZ = 80.0


def transmissibility(f_hz: NDArray, fn_hz: float, q: float) -> NDArray[np.complex128]:
    """Ground -> mass displacement of a base-driven, viscously damped resonator:
    ``(2 z wn s + wn^2) / (s^2 + 2 z wn s + wn^2)``, ``z = 1 / (2 Q)``, ``s = 2 pi i f``.

    The physical phase convention: the motion ``Re(X exp(i w t))``, so the mass lags the
    ground above resonance (phase from 0 through about -90 deg at ``fn`` towards -180).
    """
    s = 2j * np.pi * np.asarray(f_hz, dtype=float)
    wn = 2 * np.pi * fn_hz
    z = 1.0 / (2.0 * q)
    return (2 * z * wn * s + wn**2) / (s**2 + 2 * z * wn * s + wn**2)


def transmissibility_peak_hz(fn_hz: float, q: float) -> float:
    """Frequency of the peak of ``|transmissibility|``, closed form:
    ``(f / fn)^2 = (sqrt(1 + 8 z^2) - 1) / (4 z^2)`` (a little below ``fn``)."""
    z = 1.0 / (2.0 * q)
    return fn_hz * math.sqrt((math.sqrt(1 + 8 * z * z) - 1) / (4 * z * z))


def _resonator(fn_hz: float, q: float, fs_hz: float) -> tuple[NDArray, NDArray]:
    wn = 2 * np.pi * fn_hz
    z = 1.0 / (2.0 * q)
    b, a, _ = scipy.signal.cont2discrete(
        ([2 * z * wn, wn**2], [1.0, 2 * z * wn, wn**2]), 1.0 / fs_hz, method="foh"
    )
    return np.ravel(b), np.ravel(a)


def _colouring(fs_hz: float) -> tuple[NDArray, NDArray]:
    p = math.exp(-2 * math.pi * CORNER_HZ / fs_hz)
    return np.array([1.0 - p]), np.array([1.0, -p])


def _ground_scale(fs_hz: float) -> float:
    """The factor that gives the coloured ground unit variance: the first-order filter
    ``(1 - p) / (1 - p z^-1)`` turns unit white noise into variance ``(1 - p) / (1 + p)``."""
    p = math.exp(-2 * math.pi * CORNER_HZ / fs_hz)
    return math.sqrt((1 + p) / (1 - p))


def _decimation_filter(fs_hz: float) -> NDArray:
    return scipy.signal.firwin(
        DECIMATION_TAPS, DECIMATION_CUTOFF_HZ, window=("kaiser", 8.0), fs=fs_hz
    )


@dataclass(frozen=True)
class IndependentRecord:
    """A record made by :func:`two_mode_record`, with the truth it was made from.

    Attributes
    ----------
    test, reference
        ObsPy Streams, channels HH1, HH2, HHZ.
    f_hz
        Natural frequencies of modes 1 and 2 [Hz].
    q
        Quality factor of both modes, or of each (a pair).
    mode_azimuth_deg
        Azimuth of mode 1 in the lab (reference) frame, anticlockwise from +X [deg].
    sensor_azimuth_deg
        Azimuth of the test sensor's component 1 in the lab frame, anticlockwise from +X.
    self_noise
        Standard deviation of each sensor's white self-noise; each ground component has
        about unit variance (exactly unit before the decimation filter, which removes the
        0.8 % of it above 80 Hz).
    """

    test: obspy.Stream
    reference: obspy.Stream
    f_hz: tuple[float, float]
    q: float | tuple[float, float]
    mode_azimuth_deg: float
    sensor_azimuth_deg: float
    self_noise: float

    @property
    def qs(self) -> tuple[float, float]:
        """The quality factor of each mode."""
        return (self.q, self.q) if isinstance(self.q, float) else self.q

    def mode_vectors(self) -> NDArray[np.float64]:
        """(2, 2): rows the unit vectors of modes 1 and 2 in the lab frame."""
        a = math.radians(self.mode_azimuth_deg)
        return np.array([[math.cos(a), math.sin(a)], [-math.sin(a), math.cos(a)]])

    def platform_matrix(self, f_hz: NDArray) -> NDArray[np.complex128]:
        """(2, 2, n) ground -> platform horizontal displacement in the lab frame:
        ``H1 e1 e1^T + H2 e2 e2^T``."""
        e = self.mode_vectors()
        h = [transmissibility(f_hz, fn, qk) for fn, qk in zip(self.f_hz, self.qs, strict=True)]
        return sum(np.multiply.outer(np.outer(e[k], e[k]), h[k]) for k in range(2))

    def ground_psd(self, f_hz: NDArray) -> NDArray[np.float64]:
        """One-sided PSD of one horizontal (or the vertical) ground component at the output
        [unit^2/Hz]: unit white noise at the internal rate (one-sided density
        ``2 / fs_internal``) through the colouring and the decimation filter, times the
        record's scale squared (the decimated band lies below the new Nyquist frequency, so
        the density is kept)."""
        fs = FS_HZ * OVERSAMPLE
        f = np.asarray(f_hz, dtype=float)
        _, c = scipy.signal.freqz(*_colouring(fs), worN=f, fs=fs)
        _, d = scipy.signal.freqz(_decimation_filter(fs), worN=f, fs=fs)
        return np.abs(c * d) ** 2 * 2.0 / fs * _ground_scale(fs) ** 2

    @property
    def noise_psd(self) -> float:
        """One-sided PSD of each sensor's white self-noise [unit^2/Hz]."""
        return 2.0 * self.self_noise**2 / FS_HZ

    def expected_h1(self, f_hz: NDArray) -> NDArray[np.complex128]:
        """(2, 2, n) what the H1 estimator ``S_tr S_rr^-1`` converges to in the lab frame:
        the platform matrix times ``S_g / (S_g + S_n)``, the bias of the reference's
        self-noise (the horizontal ground components are independent and alike, so
        ``S_rr`` is ``(S_g + S_n) I``)."""
        s_g = self.ground_psd(f_hz)
        return self.platform_matrix(f_hz) * (s_g / (s_g + self.noise_psd))

    def psd_peak_hz(self, mode: int, step_hz: float = 1e-4) -> float:
        """Peak of the test sensor's PSD along mode ``mode`` (0 or 1):
        ``|H_mode|^2`` times the ground PSD (the self-noise, 4 orders of magnitude below
        the resonant PSD, is left out)."""
        fn = self.f_hz[mode]
        f = np.arange(fn - 1.0, fn + 1.0, step_hz)
        p = np.abs(transmissibility(f, fn, self.qs[mode])) ** 2 * self.ground_psd(f)
        return float(f[np.argmax(p)])


def _stream(data: NDArray, station: str, start: obspy.UTCDateTime) -> obspy.Stream:
    return obspy.Stream(
        [
            obspy.Trace(
                np.ascontiguousarray(x),
                header={
                    "network": "XX",
                    "station": station,
                    "location": "00",
                    "channel": f"HH{c}",
                    "sampling_rate": FS_HZ,
                    "starttime": start,
                },
            )
            for x, c in zip(data, ("1", "2", "Z"), strict=True)
        ]
    )


def two_mode_record(
    *,
    f_hz: tuple[float, float] = (40.63, 47.27),
    q: float | tuple[float, float] = 25.0,
    mode_azimuth_deg: float = 28.0,
    sensor_azimuth_deg: float = 17.0,
    duration_s: float = 1800.0,
    self_noise: float = 0.02,
    seed: int = 20180119,
) -> IndependentRecord:
    """The two-mode lab record described in the module docstring.

    Parameters
    ----------
    f_hz, q
        Natural frequencies [Hz] and quality factor of the two modes (one for both, or
        one each).
    mode_azimuth_deg
        Azimuth of mode 1 in the lab frame [deg], anticlockwise from +X.
    sensor_azimuth_deg
        Azimuth of the test sensor's component 1 in the lab frame [deg].
    duration_s
        Length of the record [s].
    self_noise
        Standard deviation of each sensor's white self-noise (the ground components have
        about unit variance).
    seed
        Seed of all the random numbers.
    """
    fs = FS_HZ * OVERSAMPLE
    n_lead = round(LEAD_S * fs)
    n_out = round(duration_s * FS_HZ)
    n_hi = n_out * OVERSAMPLE + 2 * n_lead
    rng_ground, rng_test, rng_ref = (
        np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(3)
    )
    ground = scipy.signal.lfilter(*_colouring(fs), rng_ground.normal(size=(3, n_hi)), axis=-1)

    # the ground along each mode's axis, through its resonator, back to the lab frame
    a = math.radians(mode_azimuth_deg)
    e1 = np.array([math.cos(a), math.sin(a)])
    e2 = np.array([-math.sin(a), math.cos(a)])
    g1 = e1 @ ground[:2]
    g2 = e2 @ ground[:2]
    q1, q2 = (q, q) if isinstance(q, int | float) else q
    x1 = scipy.signal.lfilter(*_resonator(f_hz[0], q1, fs), g1)
    x2 = scipy.signal.lfilter(*_resonator(f_hz[1], q2, fs), g2)
    platform = np.outer(e1, x1) + np.outer(e2, x2)  # (2, n) in the lab frame

    # the turned test sensor projects the platform motion on its own axes
    t = math.radians(sensor_azimuth_deg)
    s1 = np.array([math.cos(t), math.sin(t)])
    s2 = np.array([-math.sin(t), math.cos(t)])
    test_hi = np.array([s1 @ platform, s2 @ platform, ground[2]])

    h = _decimation_filter(fs)

    def decimate(x: NDArray) -> NDArray:
        y = scipy.signal.resample_poly(x, 1, OVERSAMPLE, axis=-1, window=h)
        k = n_lead // OVERSAMPLE
        return y[:, k : k + n_out]

    scale = _ground_scale(fs)
    ref = decimate(ground) * scale
    test = decimate(test_hi) * scale
    ref += self_noise * rng_ref.normal(size=ref.shape)
    test += self_noise * rng_test.normal(size=test.shape)
    start = obspy.UTCDateTime("2018-01-19T00:00:00")
    return IndependentRecord(
        test=_stream(test, "LVL", start),
        reference=_stream(ref, "REF", start),
        f_hz=(float(f_hz[0]), float(f_hz[1])),
        q=float(q) if isinstance(q, int | float) else (float(q[0]), float(q[1])),
        mode_azimuth_deg=float(mode_azimuth_deg),
        sensor_azimuth_deg=float(sensor_azimuth_deg),
        self_noise=float(self_noise),
    )
