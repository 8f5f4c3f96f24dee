"""Sensors on a described instrument (seislvl.frequency.instrument_sensors,
`seislvl tf --instrument ... --response`): on the described LVL every output (the six
sensors with Eq. 31's VBB terms, one sensor, a point, the platform) is selected_response's
through Eqs. 1-14; at low frequency a sensor on any instrument reads its axis's component
of the ground motion; bad outputs are refused by name."""

from __future__ import annotations

import json

import numpy as np
import pytest

from seislvl.cli import main
from seislvl.errors import ConfigError
from seislvl.frequency.instrument_registry import get_shipped
from seislvl.frequency.instrument_sensors import instrument_output
from seislvl.frequency.layout import default_layout
from seislvl.frequency.outputs import selected_response
from seislvl.model import get_preset
from seislvl.model.lvl_instrument import lvl_instrument


@pytest.mark.parametrize("preset", ["fig13", "fig14", "table1-5"])
@pytest.mark.parametrize("output", ["sensors", "VBB V", "SP2", "0.05,-0.02,0.1", "platform"])
def test_the_described_lvl_reads_as_the_lvl(preset, output):
    """Every output within 5e-12 (relative to its largest gain) of selected_response's, with
    the same names."""
    cfg = get_preset(preset).config
    f = np.linspace(1.0, 80.0, 120)
    got = instrument_output(lvl_instrument(cfg), f, output=output, q=cfg.q)
    ref = selected_response(cfg, f, output=output)
    assert got.output_names == ref.output_names and got.input_names == ref.input_names
    assert np.max(np.abs(got.values - ref.values)) <= 5e-12 * np.max(np.abs(ref.values))


def test_a_sensor_on_any_instrument_follows_the_ground_at_low_frequency():
    """Far below its modes the plate moves with the ground: each SP reads its axis's
    component of the ground's translation (1e-6 at 0.1 Hz, the SPs having no rotation
    term)."""
    plate = get_shipped("geophone-plate", get_preset("fig13").config)
    layout = default_layout()
    tf = instrument_output(plate, [0.1], output="sensors", q=50.0)
    for k, s in enumerate(layout.sensors):
        if not s.is_pendulum:
            np.testing.assert_allclose(tf.values[k, :, 0].real, np.array(s.axis) * s.gain,
                                       atol=1e-6)  # fmt: skip


def test_bad_outputs_are_refused(capsys):
    """An unknown output names itself; `tf --instrument --input foot4` ends in one line."""
    plate = get_shipped("geophone-plate", get_preset("fig13").config)
    with pytest.raises(ConfigError, match="output"):
        instrument_output(plate, [10.0], output="SP9")
    assert main(["tf", "--instrument", "lander", "--input", "foot4"]) == 2
    err = capsys.readouterr().err
    assert "--input" in err and len(err.strip().splitlines()) == 1
    assert main(["tf", "--instrument", "lander", "--response", "SP1", "--json", "--n", "20"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert json.dumps(doc, allow_nan=False)


@pytest.mark.parametrize("foot", ["foot1", "foot3"])
def test_one_foots_input_reads_as_the_lvls(foot):
    """`input="footN"` on the described LVL: selected_response's, 5e-12."""
    cfg = get_preset("fig14").config
    f = np.linspace(1.0, 80.0, 60)
    got = instrument_output(lvl_instrument(cfg), f, output="sensors", q=cfg.q, input=foot)
    ref = selected_response(cfg, f, output="sensors", input=foot)
    assert got.input_names == ref.input_names
    assert np.max(np.abs(got.values - ref.values)) <= 5e-12 * np.max(np.abs(ref.values))


def test_the_feet_add_up_to_the_rigid_ground():
    """Superposition: the three feet's responses sum to the rigid ground's (1e-12), on
    springs (the lander) and on a physical ground (the plate); a foot beyond the feet is
    refused by name."""
    from seislvl.ground.ground_presets import get_ground_preset

    cfg = get_preset("fig13").config
    f = np.linspace(1.0, 200.0, 40)
    spikes = get_ground_preset("insight").ground
    cases = [(get_shipped("lander", cfg), None), (get_shipped("geophone-plate", cfg), spikes)]
    for inst, ground in cases:
        rigid = instrument_output(inst, f, q=30.0, ground=ground).values
        feet = sum(instrument_output(inst, f, q=30.0, ground=ground, input=foot).values
                   for foot in ("foot1", "foot2", "foot3"))  # fmt: skip
        assert np.max(np.abs(feet - rigid)) <= 1e-12 * np.max(np.abs(rigid))
    with pytest.raises(ConfigError, match="input"):
        instrument_output(cases[0][0], f, input="foot4")


@pytest.mark.parametrize("point", ["nan,0,0", "0,inf,0"])
def test_a_point_that_is_not_finite_is_refused_as_typed(capsys, point):
    """A point output with a NaN or an infinite coordinate: one line naming --response and
    the value as typed (not a shifted array), exit 2."""
    assert main(["tf", "--instrument", "lander", "--response", point, "--n", "5"]) == 2
    err = capsys.readouterr().err
    assert "--response" in err and point in err and len(err.strip().splitlines()) == 1
