"""The FFT helper (no wrap-around) and the horizontal-frame rotations."""

import numpy as np
import pytest
import scipy.signal
from hypothesis import given, settings
from hypothesis import strategies as st

from seislvl.dsp import derivative, fft_apply, integrate, padded_length
from seislvl.errors import ConfigError
from seislvl.frames import rotate_horizontal, rotation_about_vertical


@given(st.integers(1, 100_000))
@settings(max_examples=60, deadline=None)
def test_padded_length_is_a_fast_length_of_at_least_twice_n(n):
    m = padded_length(n)
    assert m >= 2 * n and m == __import__("scipy.fft").fft.next_fast_len(m, real=True)


def test_a_filter_does_not_wrap_around():
    """An impulse in the last sample through a causal low-pass: nothing appears before it
    (a circular product would put the tail at the start), and the kept samples equal
    SciPy's linear filter."""
    n, fs = 400, 100.0
    x = np.zeros(n)
    x[-1] = 1.0
    b, a = scipy.signal.butter(4, 5.0, fs=fs)
    out = fft_apply(x, fs, lambda f, s: s * scipy.signal.freqz(b, a, worN=f, fs=fs)[1])
    assert np.abs(out[:-1]).max() < 1e-12
    y = np.zeros(n)
    y[0] = 1.0
    lin = scipy.signal.lfilter(b, a, y)
    got = fft_apply(y, fs, lambda f, s: s * scipy.signal.freqz(b, a, worN=f, fs=fs)[1])
    assert got[:200] == pytest.approx(lin[:200], abs=1e-6)


def test_derivative_and_integral_of_a_sine():
    fs, f0 = 200.0, 5.0
    t = np.arange(4000) / fs
    taper = scipy.signal.windows.tukey(t.size, 0.2)
    x = np.sin(2 * np.pi * f0 * t) * taper
    d = derivative(x, fs)
    inner = slice(1000, 3000)
    assert d[inner] == pytest.approx(
        2 * np.pi * f0 * np.cos(2 * np.pi * f0 * t[inner]), rel=1e-3, abs=1e-2
    )
    assert integrate(d, fs)[inner] == pytest.approx(x[inner], abs=1e-3)


def test_rotation_about_vertical_turns_anticlockwise():
    r = rotation_about_vertical(90.0)
    assert r @ [1.0, 0, 0] == pytest.approx([0, 1.0, 0], abs=1e-15)
    # a sensor turned by 30 deg reads (c x + s y, -s x + c y)
    c, s = np.cos(np.radians(30)), np.sin(np.radians(30))
    assert rotate_horizontal([1.0, 2.0], 30.0) == pytest.approx([c + 2 * s, -s + 2 * c])
    with pytest.raises(ConfigError, match="angle_deg"):
        rotation_about_vertical(float("nan"))
    with pytest.raises(ConfigError, match="xy"):
        rotate_horizontal(np.zeros((3, 4)), 10.0)


@given(st.floats(-720, 720), st.floats(-720, 720))
@settings(max_examples=60, deadline=None)
def test_rotations_compose_and_keep_lengths(a, b):
    v = np.array([[0.3, -1.2, 2.0], [1.1, 0.4, -0.7]])
    once = rotate_horizontal(rotate_horizontal(v, a), b)
    assert once == pytest.approx(rotate_horizontal(v, a + b), abs=1e-9)
    assert np.linalg.norm(once, axis=0) == pytest.approx(np.linalg.norm(v, axis=0))
