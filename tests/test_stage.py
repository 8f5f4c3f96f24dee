"""The LVL as an ObsPy response stage: A0 positive, the sign in the stage gain."""

import numpy as np
import obspy
import pytest

from seislvl.response import LVLPolesZeros, lvl_poles_zeros, lvl_response_stage, minimal_poles_zeros


def test_stage_is_unit_at_low_frequency(fig13):
    pz = minimal_poles_zeros(lvl_poles_zeros(fig13, sensor="VBB U"), band_hz=(0.01, 56.0))
    st = lvl_response_stage(pz)
    assert st.stage_gain == pytest.approx(1.0, abs=2e-3)
    assert st.normalization_factor > 0
    assert st.input_units == st.output_units == "M/S"


def test_negative_gain_is_carried_by_the_stage_gain(fig13):
    """A polarity-inverting LVL (k < 0): A0 stays positive and the stage gain is negative, so
    ObsPy (which evaluates |A0|) and freqs_zpk both give -1 x the magnitude model."""
    from obspy.core.inventory.response import InstrumentSensitivity, Response

    pz = minimal_poles_zeros(lvl_poles_zeros(fig13, sensor="SP1"), band_hz=(0.01, 56.0))
    neg = LVLPolesZeros(pz.zeros, pz.poles, -pz.gain, pz.reference_hz)
    st = lvl_response_stage(neg)
    assert st.normalization_factor > 0 and st.stage_gain < 0
    resp = Response(
        instrument_sensitivity=InstrumentSensitivity(1.0, 1.0, "M/S", "M/S"),
        response_stages=[st],
    )
    f = np.geomspace(0.1, 50.0, 100)
    got = resp.get_evalresp_response_for_frequencies(f, output="VEL")
    assert got == pytest.approx(-pz.evaluate(f), rel=1e-6)
    assert obspy is not None
