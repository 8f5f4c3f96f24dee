"""Report section "instrument" (seislvl.report.sections.instrument) and `seislvl reproduce
--instrument NAME|FILE.toml`: a described instrument's modes and pair are
instrument_modes'; its gain peaks sit on the pair within the grid step and the damping
shift; without an instrument the section describes insight-lvl on fig13 and is not in the
default report; other sections are refused beside an instrument; an instrument without a
platform says why no pair is named."""

from __future__ import annotations

import json

import numpy as np
import pytest

from seislvl.cli import main
from seislvl.errors import ConfigError
from seislvl.frequency.instrument_registry import get_shipped
from seislvl.model import eigenmodes, get_preset
from seislvl.model.instrument import load_instrument
from seislvl.model.instrument_modes import instrument_modes
from seislvl.report import Context, Settings, reproduce
from seislvl.report.sections.instrument import instrument_section


def test_a_written_description_is_reported(tmp_path, capsys):
    """`instruments --write lander` then `reproduce --instrument FILE`: exit 0, the pair is
    instrument_modes' on the file, and each gain peak is within the grid step plus
    1/(2 Q^2) of a pair frequency."""
    path = tmp_path / "lander.toml"
    assert main(["instruments", "--write", "lander", str(path)]) == 0
    out = tmp_path / "report"
    assert main(["reproduce", "--quick", "--quiet", "--instrument", str(path), "-o", str(out)]) == 0
    capsys.readouterr()
    r = json.loads((out / "results.json").read_text())["instrument"]
    m = instrument_modes(load_instrument(path))
    pair = m.frequencies_hz[list(m.horizontal_resonances().indices)]
    np.testing.assert_allclose(r["pair_hz"], pair, rtol=1e-12)
    assert r["peak_to_pair_rel"] <= r["grid_step_rel"] + 1 / (2 * r["q"] ** 2)
    assert (out / "instrument_gain.png").is_file()
    assert r["name"] == "lander" and "lander" in (out / "index.html").read_text()


def test_without_an_instrument_it_describes_the_lvl():
    """The default: insight-lvl on fig13, whose pair is the 21-DOF model's (1e-9)."""
    sec = instrument_section(Context(Settings.for_mode(True)))
    r = sec.results["instrument"]
    assert r["name"] == "insight-lvl"
    modes = eigenmodes(get_preset("fig13").config)
    ref = modes.frequencies_hz[list(modes.horizontal_resonances().indices)]
    np.testing.assert_allclose(sorted(r["pair_hz"]), sorted(ref), rtol=1e-9)


def test_other_sections_are_refused_beside_an_instrument(tmp_path, capsys):
    """With an instrument only the section "instrument" runs: another is refused by name
    (library and command line: one line, exit 2)."""
    inst = get_shipped("lander", get_preset("fig13").config)
    with pytest.raises(ConfigError, match="table1"):
        reproduce(tmp_path / "r", quick=True, sections=["table1"], instrument=inst)
    code = main(["reproduce", "--instrument", "lander", "--section", "table1", "-o",
                 str(tmp_path / "r")])  # fmt: skip
    err = capsys.readouterr().err
    assert code == 2 and "table1" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "r").exists()


def test_an_instrument_without_a_platform_says_why(tmp_path):
    """A description whose bodies have other names: the modes are reported, the pair is
    not, with the reason, and the numbers are JSON without NaN."""
    import dataclasses

    inst = get_shipped("lander", get_preset("fig13").config)
    deck = dataclasses.replace(inst.bodies[0], name="deck")
    links = tuple(dataclasses.replace(k, a="deck") for k in inst.links)
    renamed = dataclasses.replace(inst, bodies=(deck,), links=links)
    sec = instrument_section(Context(Settings.for_mode(True), instrument=renamed))
    r = sec.results["instrument"]
    assert r["pair"] is None and json.dumps(r, allow_nan=False)
    text = " ".join(b.text for b in sec.blocks if hasattr(b, "text") and b.text)
    assert "No horizontal pair" in text and "platform" in text
