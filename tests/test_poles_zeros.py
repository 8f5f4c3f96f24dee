"""The LVL as poles and zeros of the 21-DOF state-space model (viscous equivalent of Q)
and its minimal realisation."""

import dataclasses
import json

import matplotlib.pyplot as plt
import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.model import eigenmodes
from seislvl.response import (
    LVLPolesZeros,
    channel_lvl_response,
    lvl_poles_zeros,
    minimal_poles_zeros,
    zpk_response,
)

F_BAND = np.geomspace(0.1, 45.0, 300)


@pytest.mark.parametrize("sensor", ["SP1", "SP2", "SP3", "VBB U", "VBB W"])
def test_poles_zeros_reproduce_the_hysteretic_model(fig13, sensor):
    """The viscous equivalent of Q at the horizontal mode stays within 1 % in gain and 1 deg in
    phase of the hysteretic model from 0.1 to 45 Hz (Fig. 13 preset)."""
    pz = lvl_poles_zeros(fig13, sensor=sensor)
    ratio = pz.evaluate(F_BAND) / channel_lvl_response(fig13, F_BAND, sensor=sensor)
    assert np.abs(np.abs(ratio) - 1).max() < 0.01
    assert np.abs(np.degrees(np.angle(ratio))).max() < 1.0
    assert np.all(pz.poles.real < 0)  # stable
    assert pz.reference_hz == pytest.approx(eigenmodes(fig13).horizontal_frequencies_hz[0])
    # conjugate symmetry (a real system)
    assert np.allclose(np.sort_complex(pz.poles), np.sort_complex(pz.poles.conj()))


def test_minimal_realisation_removes_spurious_zeros(fig13):
    """The state-space zeros include far ones (beyond 100 times the band, the leg modes') and
    near-cancelling pairs; the minimal realisation drops them and still matches the model
    within 1 % / 1.5 deg up to 50 Hz (the far zeros' side of the imaginary axis moves the
    phase in the band by well under a degree)."""
    full = lvl_poles_zeros(fig13, sensor="VBB U")
    assert np.abs(full.zeros).max() > 100 * 2 * np.pi * 56.0
    pz = minimal_poles_zeros(full, band_hz=(0.01, 56.0))
    assert np.abs(pz.zeros).max() < 2e4
    # zeros within ten times the band are minimum phase; the leg modes' zeros beyond it
    # (1-2 kHz) may cross with the modal stand-in for Q, off the band by far
    near = pz.zeros[np.abs(pz.zeros) < 10 * 2 * np.pi * 56.0]
    assert near.size >= 6 and np.all(near.real < 0)
    assert len(pz.poles) < len(full.poles)
    f = np.geomspace(0.1, 50.0, 300)
    ratio = pz.evaluate(f) / channel_lvl_response(fig13, f, sensor="VBB U")
    assert np.abs(np.abs(ratio) - 1).max() < 0.01
    assert np.abs(np.degrees(np.angle(ratio))).max() < 1.5
    with pytest.raises(ConfigError, match="band_hz"):
        minimal_poles_zeros(full, band_hz=(10.0, 1.0))


def test_evaluation_is_freqs_zpk_of_the_product_form(fig13):
    """LVLPolesZeros.evaluate (SciPy's freqs_zpk) equals k prod(s - z) / prod(s - p)."""
    pz = minimal_poles_zeros(lvl_poles_zeros(fig13, sensor="SP2"), band_hz=(0.01, 56.0))
    s = 2j * np.pi * F_BAND
    direct = (
        pz.gain
        * np.prod(s[:, None] - pz.zeros[None, :], axis=1)
        / np.prod(s[:, None] - pz.poles[None, :], axis=1)
    )
    assert pz.evaluate(F_BAND) == pytest.approx(direct, rel=1e-12)
    assert zpk_response([], [-1.0], 2.0, [0.0]) == pytest.approx([2.0])


def test_poles_zeros_json_text_and_plot(fig13):
    pz = minimal_poles_zeros(lvl_poles_zeros(fig13, sensor="VBB U"), band_hz=(0.01, 56.0))
    d = json.loads(json.dumps(pz.to_dict()))
    assert len(d["poles_rad_s"]) == len(pz.poles) and d["gain"] == pz.gain
    back = LVLPolesZeros(
        np.array([complex(*z) for z in d["zeros_rad_s"]]),
        np.array([complex(*p) for p in d["poles_rad_s"]]),
        d["gain"],
        d["reference_hz"],
    )
    assert back.evaluate(F_BAND) == pytest.approx(pz.evaluate(F_BAND), rel=1e-12)
    text = str(pz)
    assert text.startswith(f"{len(pz.poles)} poles, {len(pz.zeros)} zeros")
    f1 = eigenmodes(fig13).horizontal_frequencies_hz[0]
    assert f"{f1:.2f} Hz" in text and "damping ratio" in text
    ax = pz.plot().ax
    assert len(ax.get_lines()) == 1
    plt.close(ax.figure)
    with pytest.raises(ConfigError, match="kh_g"):
        lvl_poles_zeros(dataclasses.replace(fig13, kh_g=float("inf")), sensor="SP1")
