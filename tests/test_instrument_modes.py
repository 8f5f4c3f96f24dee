"""The modes of a described instrument (seislvl.model.instrument_modes) and the command
lines on top: `seislvl instruments` (the shipped ones, their descriptions written as TOML)
and `seislvl modes --instrument NAME|FILE.toml`."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from seislvl.cli import main
from seislvl.errors import ConfigError
from seislvl.frequency.instrument_registry import SHIPPED
from seislvl.model import eigenmodes, get_preset
from seislvl.model.instrument import load_instrument
from seislvl.model.instrument_modes import instrument_modes
from seislvl.model.instruments import INSTRUMENTS, get_instrument
from seislvl.model.lvl_instrument import lvl_instrument


def test_the_lvls_modes_are_eigenmodes():
    """The described LVL's modes: eigenmodes' frequencies within 1e-12 (both from squared
    singular values of the factored stiffness), each
    mode's kinetic energy shares summing to 1, the pair's (fig13, 45.2 Hz) held by the
    platform's horizontal translations and tilts."""
    cfg = get_preset("fig13").config
    m = instrument_modes(lvl_instrument(cfg))
    np.testing.assert_allclose(m.frequencies_hz, np.sort(eigenmodes(cfg).frequencies_hz),
                               rtol=1e-12)  # fmt: skip
    np.testing.assert_allclose(m.energy.sum(axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(m.body_shares().sum(axis=1), 1.0, atol=1e-12)
    pair = np.flatnonzero(np.abs(m.frequencies_hz - 45.18) < 0.05)
    assert pair.size == 2
    for j in pair:
        assert m.dominant(j)[0].startswith("platform") and m.body_shares()[j, 0] > 0.9
    doc = m.to_dict()
    assert len(doc["modes"]) == 21 and json.dumps(doc)
    assert m.plot().ax.get_ylabel() == "frequency [Hz]"


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_instruments_are_listed_and_written(capsys, tmp_path):
    """`seislvl instruments` lists every shipped instrument with its source (text and
    JSON); --write gives a TOML description that reads back as the same instrument."""
    code, out, _ = run(capsys, "instruments")
    assert code == 0 and all(name in out for name in SHIPPED)
    code, out, _ = run(capsys, "instruments", "--json")
    assert {d["name"] for d in json.loads(out)} == set(SHIPPED)
    assert set(INSTRUMENTS) | {"geophone-plate", "lander"} == set(SHIPPED)
    path = tmp_path / "lsa.toml"
    code, out, _ = run(capsys, "instruments", "--write", "insight-lvl-lsa-open", str(path),
                       "--preset", "table1-6")  # fmt: skip
    assert code == 0 and f"wrote {path}" in out
    assert load_instrument(path) == get_instrument("insight-lvl-lsa-open",
                                                   get_preset("table1-6").config)  # fmt: skip


def test_modes_of_a_described_instrument(capsys, tmp_path):
    """`seislvl modes --instrument FILE.toml` gives the modes of the description (the open
    LSA's 3.8 Hz first), in text and JSON; a shipped name works on the configuration."""
    path = tmp_path / "lsa.toml"
    run(capsys, "instruments", "--write", "insight-lvl-lsa-open", str(path))
    code, out, _ = run(capsys, "modes", "--instrument", str(path), "--json")
    assert code == 0
    doc = json.loads(out)
    assert doc["modes"][0]["dominant"] == "lsa ux"
    assert doc["modes"][0]["freq_hz"] == pytest.approx(3.8, rel=1e-3)
    code, out, _ = run(capsys, "modes", "--instrument", "insight-lvl", "--preset", "fig14")
    assert code == 0 and out.startswith("insight-lvl: 21 modes")


@pytest.mark.parametrize(
    "argv, name",
    [
        (["modes", "--instrument", "nowhere"], "instrument"),
        (["modes", "--instrument", "insight-lvl", "--all"], "--all"),
        (["modes", "--instrument", "insight-lvl", "--translation-only"], "--translation-only"),
        (["instruments", "--write", "nowhere", "x.toml"], "instrument"),
    ],
)
def test_bad_instrument_options_end_in_one_line(capsys, argv, name):
    """Unknown names and options that would not be used: one line naming them, exit 2."""
    code, _, err = run(capsys, *argv)
    assert code == 2 and name in err and len(err.strip().splitlines()) == 1


def test_a_bad_description_file_ends_in_one_line(capsys, tmp_path):
    """A description with a body no link holds, or one that is not TOML: one line, exit 2."""
    path = tmp_path / "bad.toml"
    path.write_text("bodies = [", encoding="utf-8")
    code, _, err = run(capsys, "modes", "--instrument", str(path))
    assert code == 2 and "instrument file" in err and len(err.strip().splitlines()) == 1
    path.write_text('[[bodies]]\nname = "b"\nmass_kg = 1.0\ncg_m = [0.0, 0.0, 0.0]\n'
                    'inertia_kg_m2 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]\n',
                    encoding="utf-8")  # fmt: skip
    code, _, err = run(capsys, "modes", "--instrument", str(path))
    assert code == 2 and "links" in err and len(err.strip().splitlines()) == 1


def _same_pair(cfg):
    m = instrument_modes(lvl_instrument(cfg))
    ours, theirs = m.horizontal_resonances(), eigenmodes(cfg).horizontal_resonances()
    f_ours = m.frequencies_hz[list(ours.indices)]
    f_theirs = eigenmodes(cfg).frequencies_hz[list(theirs.indices)]
    return ours, theirs, f_ours, f_theirs


@pytest.mark.parametrize("name", ["table1-1", "table1-3", "table1-5", "fig13", "fig14",
                                  "mars-nominal"])  # fmt: skip
def test_the_general_pair_rule_names_the_lvls_pair(name):
    """The pair rule written in what it needs (the platform's horizontal translation, the
    participation, the ground strain share) names on the described LVL the pair, the flags
    and the frequencies (1e-10) that the LVL's own modes name."""
    ours, theirs, f_ours, f_theirs = _same_pair(get_preset(name).config)
    assert ours.indices == theirs.indices
    assert (ours.ambiguous, ours.degenerate) == (theirs.ambiguous, theirs.degenerate)
    np.testing.assert_allclose(f_ours, f_theirs, rtol=1e-10)


def test_the_general_pair_rule_on_feet_that_differ():
    """Twenty grounds drawn per foot (kh_g 1e4-1e7, C_g 1e2-1e6, kv_g 1e5-1e8, log-uniform,
    seed 3) on the fig13 geometry: the same pair frequencies (1e-9) as the LVL's rule, and
    the same flags."""
    import dataclasses

    rng = np.random.default_rng(3)
    base = get_preset("fig13").config
    for _ in range(20):
        cfg = dataclasses.replace(base, kh_g=tuple(10 ** rng.uniform(4, 7, 3)),
                                  c_g=tuple(10 ** rng.uniform(2, 6, 3)),
                                  kv_g=tuple(10 ** rng.uniform(5, 8, 3)))  # fmt: skip
        ours, theirs, f_ours, f_theirs = _same_pair(cfg)
        np.testing.assert_allclose(f_ours, f_theirs, rtol=1e-9)
        assert (ours.ambiguous, ours.degenerate) == (theirs.ambiguous, theirs.degenerate)


def test_the_pair_is_said_where_there_is_a_platform(capsys):
    """The text and JSON name the pair for an instrument with a platform; a platform that
    keeps no horizontal translation is refused by name."""
    m = instrument_modes(lvl_instrument(get_preset("fig13").config))
    assert "horizontal pair of the platform" in m.format_text()
    assert m.to_dict()["horizontal_pair"]["freq_hz"][0] == pytest.approx(45.17, abs=0.01)
    with pytest.raises(ConfigError, match="platform"):
        m.horizontal_resonances("leg9")


def test_a_description_file_takes_no_set_and_says_when_it_has_no_pair(capsys, tmp_path):
    """`modes --instrument FILE.toml --set kh_g=...` is refused (the file holds its springs);
    an instrument without a platform says why it names no pair; an unknown key in a table is
    named as such."""
    from seislvl.model.instrument import instrument_from_dict

    path = tmp_path / "lvl.toml"
    run(capsys, "instruments", "--write", "insight-lvl", str(path))
    code, _, err = run(capsys, "modes", "--instrument", str(path), "--set", "kh_g=2e5")
    assert code == 2 and "--set" in err and len(err.strip().splitlines()) == 1
    lvl = lvl_instrument(get_preset("fig13").config)
    renamed = dataclasses.replace(lvl, bodies=tuple(
        dataclasses.replace(b, name="deck") if b.name == "platform" else b for b in lvl.bodies),
        links=tuple(dataclasses.replace(k, a="deck") if k.a == "platform" else k
                    for k in lvl.links))  # fmt: skip
    assert "no horizontal pair" in instrument_modes(renamed).format_text()
    with pytest.raises(ConfigError, match="an unknown key"):
        instrument_from_dict({"bodies": [{"name": "b", "mas_kg": 1.0, "cg_m": [0, 0, 0]}]})


@pytest.mark.parametrize("rocking", [5.0, 1e8, 1e12])
def test_a_symmetric_pair_stays_degenerate_however_stiff_the_rocking(rocking):
    """The plate's threefold symmetry makes its sway pair degenerate; the eigenvalues come
    from squared singular values (error eps sqrt(lambda_max / lambda)), so the pair's split
    stays below the rule's degeneracy limit even with rocking springs up to the allowed
    1e12 N m/rad (a generalised eigensolver's eps lambda_max / lambda split it by 1e-10 at
    1e8)."""
    from seislvl.model.geophone_plate import geophone_plate_instrument

    m = instrument_modes(geophone_plate_instrument(4.7e5, 5.4e5, rocking))
    assert m.horizontal_resonances().degenerate


@pytest.mark.parametrize(
    "argv, name",
    [
        (["instruments", "--preset", "nosuch"], "preset"),
        (["instruments", "--preset", "fig14"], "--preset"),
        (["instruments", "--set", "kh_g=1e5", "--write", "lander", "x.toml"], "--set"),
        (["instruments", "--config", "c.toml", "--write", "geophone-plate", "x.toml"], "--config"),
    ],
)
def test_instruments_never_ignore_a_configuration(capsys, tmp_path, monkeypatch, argv, name):
    """A configuration is used only to write an instrument built on it: otherwise it is
    refused by name (one line, exit 2), and a bad one is refused even without --write."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "c.toml").write_text("", encoding="utf-8")
    code, _, err = run(capsys, *argv)
    assert code == 2 and name in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x.toml").exists()
