"""The records analysis (Sects. 3.3-3.4, Fig. 8) on a lab record made without seislvl.

``independent_records.two_mode_record`` integrates two damped single-degree-of-freedom
resonators (natural frequencies f1, f2, quality factor Q) along perpendicular principal
axes at azimuth ``a`` in the lab frame, driven through their base by coloured ground noise,
and reads them with a test sensor turned by ``t`` about the vertical (component 1 along
``(cos t, sin t)``, anticlockwise from +X towards +Y seen from above, the convention the
package documents in ``seislvl.frames``).  The truth below is the analytic one of that
oscillator: ``transmissibility``, its peak, the ground and self-noise PSDs.

Statistical tolerances are derived from the record (the number of Welch segments and the
noise-to-signal ratio at the frequency concerned) and set at four standard deviations; a
systematic tolerance is named with its source.
"""

import math

import numpy as np
import pytest
import scipy.signal
from independent_records import (
    FS_HZ,
    OVERSAMPLE,
    _resonator,
    transmissibility,
    transmissibility_peak_hz,
    two_mode_record,
)

from seislvl.records import pick_from_psd, pick_from_transfer, relative_transfer

#: The package's default Welch segment [s] (``relative_transfer``, ``pick_from_psd``).
SEGMENT_S = 20.0
#: The paper's uncertainty of a measured resonance, and its PSD-transfer agreement [Hz]
#: (Sect. 3.4, Fig. 8).
PAPER_RESONANCE_UNCERTAINTY_HZ = 0.3


def _segments(n_samples: int) -> int:
    """Half-overlapping Welch segments of SEGMENT_S in the record."""
    m = round(SEGMENT_S * FS_HZ)
    return (n_samples - m) // (m // 2) + 1


def _wrap180(d):
    """Difference of two axis azimuths (defined modulo 180 deg), in [-90, 90)."""
    return (np.asarray(d) + 90.0) % 180.0 - 90.0


@pytest.fixture(scope="module")
def record():
    """One hour at 200 sps: f = 40.63 / 47.27 Hz, Q = 25, mode 1 at 28 deg, the test sensor
    turned by +17 deg."""
    return two_mode_record(duration_s=3600.0)


@pytest.fixture(scope="module")
def analysis(record):
    tf = relative_transfer(record.test, record.reference)
    angle = tf.rotation_deg
    return {
        "tf": tf,
        "angle": angle,
        "transfer": pick_from_transfer(tf),
        "psd": pick_from_psd(record.test),
        "n_seg": _segments(record.test[0].stats.npts),
    }


def test_the_generator_is_the_analytic_oscillator(record):
    """The record's own truth: each discretised resonator is the analytic base-driven
    single-DOF transmissibility times the first-order hold's droop
    ``1 - (pi f / fs)^2 / 3`` (within 1e-4 below 60 Hz); the closed-form peak of
    ``|transmissibility|`` is its numerical maximum; and the reference's Welch PSD (SciPy)
    is the analytic ground-plus-noise PSD within 4 standard deviations of the estimate."""
    fs = FS_HZ * OVERSAMPLE
    f = np.array([1.0, 10.0, 30.0, 40.63, 47.27, 60.0])
    for fn in record.f_hz:
        b, a = _resonator(fn, record.q, fs)
        _, hd = scipy.signal.freqz(b, a, worN=f, fs=fs)
        droop = 1 - (np.pi * f / fs) ** 2 / 3
        assert hd / transmissibility(f, fn, record.q) == pytest.approx(droop, abs=1e-4)
        grid = np.arange(fn - 1, fn + 1, 1e-5)
        numeric = grid[np.argmax(np.abs(transmissibility(grid, fn, record.q)))]
        assert transmissibility_peak_hz(fn, record.q) == pytest.approx(numeric, abs=2e-5)
    x = record.reference[0].data
    fw, pw = scipy.signal.welch(x, fs=FS_HZ, nperseg=round(SEGMENT_S * FS_HZ))
    band = (fw > 5) & (fw < 30)
    expected = record.ground_psd(fw[band]) + record.noise_psd
    rel = pw[band] / expected - 1
    sigma_mean = 1 / math.sqrt(_segments(x.size) * band.sum())
    assert abs(rel.mean()) < 4 * sigma_mean


def test_alignment_recovers_the_sensor_rotation_with_its_sign(record, analysis):
    """The rotation of the test sensor (Sect. 3.3.1): +17 deg anticlockwise, physically
    applied as a projection on the turned axes, is found as +17 deg, the sign
    ``relative_transfer`` documents (the angle that turns the test horizontals back).

    Tolerance: 4 sigma of the noise-limited estimate, sigma =
    sqrt(mean(S_n / S_g) / (2 n_seg n_bins)) over the 1-15 Hz alignment band (0.003 deg);
    the bias of the two modes' different gains there is 3e-4 deg (computed from the
    analytic platform matrix), well below it."""
    f = np.arange(1.0, 15.0 + 1e-9, 1 / SEGMENT_S)
    ratio = np.mean(record.noise_psd / record.ground_psd(f))
    sigma = math.degrees(math.sqrt(ratio / (2 * analysis["n_seg"] * f.size)))
    assert analysis["angle"] == pytest.approx(record.sensor_azimuth_deg, abs=4 * sigma)


def test_transfer_picks_recover_both_modes_and_their_axes(record, analysis):
    """Transfer-function picks (Sect. 3.4): each frequency within 4 of its stated sigma of
    the peak of the analytic transmissibility (the README's bound for these picks; the
    peak is 0.016-0.019 Hz below f_n at Q = 25), the stated sigma no larger than the
    paper's 0.3 Hz, no flag; the azimuths, in the reference frame after alignment, are the
    principal axes (28 and 118 deg) within 4 sigma of the direction estimate,
    sigma = sqrt(S_n / (n_seg S_g)) |H_1| / |H_1 - H_2| at each pick."""
    p = analysis["transfer"]
    truth = np.array([transmissibility_peak_hz(fn, record.q) for fn in record.f_hz])
    assert not p.flagged
    assert np.all(p.uncertainty_hz <= PAPER_RESONANCE_UNCERTAINTY_HZ)
    assert np.all(np.abs(p.freq_hz - truth) <= 4 * p.uncertainty_hz)
    # and a bound that does not lean on the stated sigma: two bins of the 20 s segments
    assert np.all(np.abs(p.freq_hz - truth) <= 2 / SEGMENT_S)
    axes = record.mode_azimuth_deg + np.array([0.0, 90.0])
    for k in range(2):
        fk = np.array([truth[k]])
        h = [transmissibility(fk, fn, record.q)[0] for fn in record.f_hz]
        ratio = record.noise_psd / record.ground_psd(fk)[0]
        sigma = math.degrees(
            math.sqrt(ratio / analysis["n_seg"]) * abs(h[k]) / abs(h[k] - h[1 - k])
        )
        assert abs(_wrap180(p.direction_deg[k] - axes[k])) <= 4 * sigma


def test_psd_picks_recover_both_modes_in_the_sensor_frame(record, analysis):
    """PSD picks without a reference (Sect. 3.4, as on Mars): each frequency within the
    paper's 0.3 Hz and within 4 stated sigma of the peak of the analytic test PSD
    ``|H_k|^2 S_g``; the azimuths are in the test sensor's frame, 28 - 17 = 11 deg and
    101 deg, within 4 sigma of the Welch estimate of the co-spectral matrix's eigenvector,
    sigma = sqrt(l1 l2 / (2 n_seg)) / (l1 - l2) with l_k the PSDs along the two axes; the
    peak PSD is the analytic one in the record's units [unit^2/Hz] within 20 % (one Welch
    bin scatters by 1/sqrt(n_seg) = 5 %, and the highest bin near a peak is biased up by
    about that)."""
    p = analysis["psd"]
    truth = np.array([record.psd_peak_hz(k) for k in range(2)])
    assert not p.flagged
    assert np.all(np.abs(p.freq_hz - truth) <= PAPER_RESONANCE_UNCERTAINTY_HZ)
    assert np.all(np.abs(p.freq_hz - truth) <= 4 * p.uncertainty_hz)
    axes = record.mode_azimuth_deg - record.sensor_azimuth_deg + np.array([0.0, 90.0])
    for k in range(2):
        fk = np.array([truth[k]])
        s_g = record.ground_psd(fk)[0]
        lam = [abs(transmissibility(fk, fn, record.q)[0]) ** 2 * s_g for fn in record.f_hz]
        l1, l2 = lam[k], lam[1 - k]
        sigma = math.degrees(math.sqrt(l1 * l2 / (2 * analysis["n_seg"])) / (l1 - l2))
        assert abs(_wrap180(p.direction_deg[k] - axes[k])) <= 4 * sigma
        assert p.amplitude[k] == pytest.approx(l1 + record.noise_psd, rel=0.2)


def test_relative_transfer_away_from_resonance_is_the_single_dof_value(record, analysis):
    """Well below the resonances (9.5-10.5 Hz), H1 along each principal axis is the
    single-DOF transmissibility, |H| = 1.064 and 1.046 (Eq. 14's rigid-ground limit rises
    as 1 / (1 - (f / f_n)^2)), and the cross term between the axes vanishes; at each peak
    the transfer pick's amplitude is |H| there (about Q).  Expected values include the
    reference self-noise's bias S_g / (S_g + S_n) of the H1 estimator (6e-4 at 10 Hz,
    1 % at the peaks).

    Tolerance 3e-3 relative at 10 Hz: the estimate's scatter there is
    sqrt((1 - coh) / (2 n_seg)) = 1.4e-3 per bin (coh = 1 - 2 S_n / S_g), averaged over 21
    bins; the hold's droop is 8e-5.  At the peaks, 2 %: 5 sigma of one bin (4e-3)."""
    tf = analysis["tf"]
    f = tf.freq_hz
    band = (f >= 9.5) & (f <= 10.5)
    e = record.mode_vectors()
    measured = np.einsum("ki,ijf,lj->klf", e, tf.h1[:2, :2, band], e)
    expected = np.einsum("ki,ijf,lj->klf", e, record.expected_h1(f[band]), e)
    for k in range(2):
        gain = np.abs(measured[k, k]).mean()
        assert gain == pytest.approx(np.abs(expected[k, k]).mean(), rel=3e-3)
        assert abs(gain - 1) > 0.04  # the resonator's rise is resolved, not unity
        assert abs(measured[k, 1 - k].mean()) < 3e-3
    p = analysis["transfer"]
    for k in range(2):
        fk = np.array([transmissibility_peak_hz(record.f_hz[k], record.q)])
        peak = abs(e[k] @ record.expected_h1(fk)[:, :, 0] @ e[k])
        assert p.amplitude[k] == pytest.approx(peak, rel=0.02)


def _half_power_width(f, power):
    above = f[power >= power.max() / 2]
    return float(above[-1] - above[0])


@pytest.mark.parametrize("method", ["psd", "transfer"])
def test_pick_width_is_the_half_power_width(record, analysis, method):
    """A pick's ``width_hz`` is documented as the half-power full width: that of the analytic
    test PSD |H_k|^2 S_g for a PSD pick, of |H_k|^2 for a transfer pick (about f_n / Q = 1.6
    and 1.9 Hz here).  The package counts the bins from the first one at or below half power
    on either side, so the width lies between the true one and two bins (0.1 Hz) more, give
    or take the estimate's scatter.  For the PSD the peak bin's relative error e
    (1/sqrt(n_seg) = 5 %) narrows a resonance's width by e, and each half-power crossing
    moves by e / 2 of a half-width, so sigma = w sqrt(1.5 / n_seg) (0.1 Hz); H1 divides the
    ground's scatter out, leaving 0.05 Hz."""
    p = analysis[method]
    df = 1 / SEGMENT_S
    for k in range(2):
        fn = record.f_hz[k]
        grid = np.arange(fn - 3, fn + 3, 1e-4)
        power = np.abs(transmissibility(grid, fn, record.q)) ** 2
        if method == "psd":
            power = power * record.ground_psd(grid)
        true = _half_power_width(grid, power)
        slack = 4 * true * math.sqrt(1.5 / analysis["n_seg"]) if method == "psd" else 0.05
        assert true - slack <= p.width_hz[k] <= true + 2 * df + slack


def test_h1_phase_is_the_physical_lag(record, analysis):
    """A base-driven resonator lags its ground: the phase of the transmissibility passes
    -90 deg near f_n (here -88.9 deg at the peak).  H1 along each principal axis has that
    phase within 3 deg (the estimate's phase scatter at the peak is about 0.2 deg)."""
    tf = analysis["tf"]
    e = record.mode_vectors()
    for k in range(2):
        fk = transmissibility_peak_hz(record.f_hz[k], record.q)
        i = int(np.argmin(np.abs(tf.freq_hz - fk)))
        measured = e[k] @ tf.h1[:2, :2, i] @ e[k]
        expected = e[k] @ record.expected_h1(tf.freq_hz[i : i + 1])[:, :, 0] @ e[k]
        assert np.degrees(np.angle(expected)) < -80
        assert np.degrees(abs(np.angle(measured / expected))) < 3.0


@pytest.mark.slow
def test_stated_uncertainty_covers_independent_records():
    """The README's coverage of the transfer picks' stated uncertainty (Sect. 3.4), on
    records the package did not make: over 8 independent 15-minute records the analytic
    peaks lie within 2 sigma of the picks in at least 75 % of the cases and within
    4 sigma in all."""
    z = []
    for seed in range(8):
        rec = two_mode_record(duration_s=900.0, seed=seed)
        p = pick_from_transfer(relative_transfer(rec.test, rec.reference))
        assert p.reliable and "sub-windows" in p.uncertainty_note
        truth = np.array([transmissibility_peak_hz(fn, rec.q) for fn in rec.f_hz])
        z.append((p.freq_hz - truth) / p.uncertainty_hz)
    z = np.abs(np.array(z))
    assert (z < 2).mean() >= 0.75 and z.max() < 4
