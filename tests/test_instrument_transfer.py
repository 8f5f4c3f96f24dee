"""Transfer functions of a described instrument (seislvl.frequency.instrument_transfer):
the described LVL's against Eq. 14's (frequency_response) on every preset and with rigid
ground links, the static limit, the open LSA's lifted peak against its modes, and the
command line's `seislvl tf --instrument`."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from seislvl.cli import main
from seislvl.frequency.instrument_transfer import instrument_response
from seislvl.frequency.transfer import frequency_response
from seislvl.model import get_preset
from seislvl.model.attachments import lsa_instrument
from seislvl.model.instrument_modes import instrument_modes
from seislvl.model.lvl_instrument import lvl_instrument
from seislvl.model.presets import preset_names

F = np.linspace(0.5, 120.0, 240)


@pytest.mark.parametrize("name", preset_names())
def test_the_described_lvls_response_is_eq14s(name):
    """Ground x, y, z -> platform translation at the assembly CoG and rotations: the
    described LVL's within 1e-12 of frequency_response's direct solve (the preset's Q on
    the ground links)."""
    cfg = get_preset(name).config
    ref = frequency_response(cfg, F, method="direct").values
    got = instrument_response(lvl_instrument(cfg), F, q=cfg.q).values
    assert np.max(np.abs(got - ref)) <= 1e-12 * np.max(np.abs(ref))


@pytest.mark.parametrize("field", ["kh_g", "kv_g", "c_g"])
def test_rigid_ground_links_are_the_same_constraints(field):
    """A rigid ground spring or torque (a constraint with the ground's motion on its right
    side): the same response as Eq. 14's, within 1e-10."""
    cfg = dataclasses.replace(get_preset("fig13").config, **{field: (math.inf,) * 3})
    ref = frequency_response(cfg, F, method="direct").values
    got = instrument_response(lvl_instrument(cfg), F, q=cfg.q).values
    assert np.max(np.abs(got - ref)) <= 1e-10 * np.max(np.abs(ref))


def test_the_platform_follows_the_ground_at_low_frequency():
    """Far below every mode the instrument moves with the ground: unit translation along
    the input, no rotation (1e-5 at 0.01 Hz)."""
    h = instrument_response(lvl_instrument(get_preset("mars-nominal").config), [0.01]).values
    np.testing.assert_allclose(h[:3, :, 0], np.eye(3), atol=1e-5)
    np.testing.assert_allclose(h[3:, :, 0], 0.0, atol=1e-5)


def test_the_open_lsas_peak_is_its_lifted_pair():
    """The open LSA (Table 1 row 6): the platform's x gain peaks at the lifted pair's
    frequency (within the grid step), not where it was without the LSA."""
    cfg = get_preset("table1-6").config
    f = np.linspace(30.0, 45.0, 3001)
    lsa = lsa_instrument(cfg)
    gain = np.abs(instrument_response(lsa, f, q=cfg.q).values[0, 0])
    pair = instrument_modes(lsa).frequencies_hz[3:5]
    peak = f[np.argmax(gain)]
    assert np.min(np.abs(pair - peak)) < 0.05
    before = instrument_modes(lvl_instrument(cfg)).frequencies_hz[:2]
    assert np.min(np.abs(before - peak)) > 0.3


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_tf_takes_an_instrument(capsys, tmp_path):
    """`seislvl tf --instrument FILE.toml` gives the platform's response (JSON), the same as
    the library's; a foot it does not have and a layout without sensor outputs end in one line
    (exit 2)."""
    path = tmp_path / "lvl.toml"
    run(capsys, "instruments", "--write", "insight-lvl", str(path), "--preset", "fig14")
    code, out, _ = run(capsys, "tf", "--instrument", str(path), "--preset", "fig14",
                       "--fmin", "10", "--fmax", "60", "--n", "50", "--json")  # fmt: skip
    assert code == 0 and '"platform x"' in out
    for extra in (["--input", "foot4"], ["--layout", "x.toml"]):
        code, _, err = run(capsys, "tf", "--instrument", "insight-lvl", *extra)
        assert code == 2 and extra[0] in err and len(err.strip().splitlines()) == 1


def test_what_cannot_be_answered_is_refused():
    """Exactly at an undamped resonance (no loss) a SolverError; Q below 1, a boolean Q and
    an unknown platform refused by name; the outputs named after the body that gives them."""
    from seislvl.errors import ConfigError, SolverError

    lvl = lvl_instrument(get_preset("fig13").config)
    f0 = instrument_modes(lvl).frequencies_hz[0]
    with pytest.raises(SolverError, match="singular"):
        instrument_response(lvl, [f0])
    for q in (0.5, True):
        with pytest.raises(ConfigError, match="q"):
            instrument_response(lvl, [10.0], q=q)
    with pytest.raises(ConfigError, match="platform"):
        instrument_response(lvl, [10.0], platform="deck")
    assert instrument_response(lvl, [10.0], platform="leg1").output_names[0] == "leg1 x"


def test_a_description_file_takes_no_other_springs(capsys, tmp_path):
    """With --instrument FILE.toml the file holds the springs: --set of anything but q is
    refused in one line; q is used.  A written field tripod carries its own source."""
    path = tmp_path / "tripod.toml"
    run(capsys, "instruments", "--write", "field-tripod", str(path))
    assert "Myhill" in path.read_text(encoding="utf-8")
    code, _, err = run(capsys, "tf", "--instrument", str(path), "--set", "kh_g=1e4")
    assert code == 2 and "--set" in err and len(err.strip().splitlines()) == 1
    code, _, _ = run(capsys, "tf", "--instrument", str(path), "--set", "q=20", "--n", "20")
    assert code == 0


def test_an_instrument_held_rigidly_moves_with_the_ground(tmp_path, capsys):
    """Every ground link rigid: no free coordinate is left, and the platform moves with
    the ground (gains 1 and 0, no crash); one foot moving alone would stretch the rigid
    feet, refused by name."""
    path = tmp_path / "rigid.toml"
    run(capsys, "instruments", "--write", "geophone-plate", str(path))
    text = "\n".join('k_h = "inf"' if line.startswith("k_h =") else
                     'k_v = "inf"' if line.startswith("k_v =") else line
                     for line in path.read_text().splitlines())  # fmt: skip
    path.write_text(text + "\n")
    from seislvl.model.instrument import load_instrument

    tf = instrument_response(load_instrument(path), [1.0, 50.0], q=30.0)
    np.testing.assert_allclose(np.abs(tf.values[:3, :, :]), np.eye(3)[:, :, None] * np.ones(2),
                               atol=1e-12)  # fmt: skip
    code, _, err = run(capsys, "tf", "--instrument", str(path), "--input", "foot1", "--n", "3")
    assert code == 2 and "--input" in err and len(err.strip().splitlines()) == 1
