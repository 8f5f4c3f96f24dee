"""Hostile command lines: every bad one ends with exit code 2 and exactly one line on standard
error (``seislvl: error: ...``), never a traceback, and leaves no file behind.

The table below crosses every subcommand with bad numbers (NaN, infinities, out-of-range,
negative, huge, not numbers), wrong types in configuration files, missing and unreadable
inputs, non-UTF-8 files and unwritable outputs; the hypothesis tests throw generated text and
numbers at the options and at ``--set``.  All run in process through
:func:`seislvl.cli.app.main`.
"""

from __future__ import annotations

import json
import math
import os
import string

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from seislvl.cli import main

NONFINITE = ["nan", "inf", "-inf", "1e400", "abc", "", "0x", "1,5"]
NEGATIVE = ["-1", "-1e-300"]
HUGE = ["1e308", "1e30"]
BAD_INTS = ["1.5", "x", "nan", "inf", "1e400", ""]

STIFFNESSES = ["kv_p", "kh_p", "kr_p", "kv_g", "kh_g", "c_g"]
BAD_STIFFNESS = ["nan", "-inf", "-1", "1e13", "1e308", "abc", "1,2", "1,2,3,4", "true"]
BAD_FIELDS = {
    "q": ["0", "0.5", "1e-308", "-1", "nan", "-inf", "x", "1,2,3"],
    "total_mass_kg": ["0", "-1", "nan", "inf", "0.1", "1e400"],
    "leg_lengths_m": ["0.3", "75.5", "nan", "inf", "-0.1", "0.08,0.09", "0.08,0.09,x"],
    "leg_masses_kg": ["0", "-1", "nan", "inf", "100"],
    "cg_height_m": ["1", "nan", "inf", "-0.6"],
    "leg_tube_radius_m": ["0", "0.2", "nan", "-1"],
    "leg_circle_radius_m": ["0", "-1", "nan", "inf"],
    "total_inertia_kg_m2": ["1,2,3", "1,0,0,0,1,0,0,0,-1", "1,2,0,0,1,0,0,0,1", "nan", "1e400"],
    "foo": ["1"],
}


def _number_cases() -> list[list[str]]:
    """Bad values of every numeric option (parse-time refusals: fast)."""
    cases: list[list[str]] = []

    def add(prefix: list[str], option: str, values: list[str], suffix: list[str] = ()) -> None:
        for v in values:
            cases.append([*prefix, option, v, *suffix])

    fx = ["--fx", "45", "--fy", "46"]
    add(["sweep", "kh_g"], "--min", NONFINITE + ["-1", "0"])
    add(["sweep", "kh_g"], "--max", NONFINITE + ["-5", "0"])
    add(["sweep", "kh_g"], "--n", BAD_INTS + ["1", "0", "-3", "1e9"])
    add(["sweep", "kh_g", "--min", "1e4"], "--max", ["1e13", "1e308"])
    add(["tf"], "--fmin", NONFINITE + NEGATIVE + HUGE)
    add(["tf"], "--fmax", NONFINITE + NEGATIVE + HUGE + ["0", "1e5"])
    add(["tf"], "--n", BAD_INTS + ["1", "0", "-1", "100000000", "1e9"])
    add(["tf", "--fmin", "10"], "--fmax", ["1", "10"])
    add(["tf", "--n", "5"], "--response", ["nowhere", "1,2", "a,b,c", "nan,0,0x", ""])
    add(["tf", "--n", "5"], "--response", ["nan,0,0", "0,inf,0", "1e308,0,0", "0,0,11"])
    add(["tf"], "--input", ["foot4", "", "rigid2"])
    add(["level"], "--tilt-x", NONFINITE + ["20", "-16", "1e300"])
    add(["level", "--tilt-x", "1"], "--tilt-y", NONFINITE + ["16"])
    for k in range(3):
        for v in NONFINITE + ["75.5", "0", "-0.08"]:
            lengths = ["0.08", "0.09", "0.1"]
            lengths[k] = v
            cases.append(["tilt", *lengths])
    add(["invert", "mc", "--fy", "46"], "--fx", NONFINITE + NEGATIVE + HUGE + ["0"])
    add(["invert", "mc", "--fx", "45"], "--fy", NONFINITE + NEGATIVE + HUGE + ["0"])
    add(["invert", "mc", *fx], "--sigma", NONFINITE + NEGATIVE + ["0", "1e300"])
    add(["invert", "mc", *fx], "--draws", BAD_INTS + ["0", "-1", "1e12"])
    add(["invert", "mc", *fx], "--seed", BAD_INTS + ["-1", "-99"])
    add(["invert", "mc", *fx], "--radius", NONFINITE + NEGATIVE + ["0", "1e9"])
    add(["invert", "mc", *fx], "--sigma-dir", ["0", "-1", "nan", "91"], ["--directions", "0", "90"])
    for opt in ("--kh-range", "--c-range", "--kv-range"):
        for lo, hi in [
            ("nan", "1e5"),
            ("1e4", "inf"),
            ("0", "1e5"),
            ("-1", "1e5"),
            ("1e4", "1e13"),
        ]:
            cases.append(["invert", "mc", *fx, opt, lo, hi])
    for dx, dy in [("nan", "0"), ("0", "inf"), ("x", "0")]:
        cases.append(["invert", "mc", *fx, "--directions", dx, dy])
    add(["ground"], "--E", NONFINITE + NEGATIVE + ["0", "1e300"])
    add(["ground", "--E", "2e7"], "--nu", NONFINITE + ["0.5", "0.6", "-1", "-2"])
    add(["ground", "--E", "2e7"], "--radius", NONFINITE + NEGATIVE + ["0", "1e9"])
    add(["ground", "--vs", "100"], "--rho", NONFINITE + NEGATIVE + ["0", "1e300"])
    add(["ground", "--rho", "1300"], "--vs", NONFINITE + NEGATIVE + ["0", "1e300"])
    add(["ground", "--rho", "1300"], "--v-p-modulus", NONFINITE + ["0", "-5"])
    out = ["-o", "OUT"]
    add(["synth-noise", *out], "--hours", NONFINITE + NEGATIVE + ["0", "1000", "1e300"])
    add(["synth-noise", *out], "--fs", NONFINITE + NEGATIVE + ["0", "1e6"])
    add(["synth-noise", *out], "--rotate", NONFINITE)
    add(["synth-noise", *out], "--seed", BAD_INTS + ["-1"])
    add(["synth-noise", *out, "--fs", "1e-6"], "--hours", ["1e-6"])
    add(["resonance", "REC"], "--window", NONFINITE + NEGATIVE)
    add(["resonance", "REC"], "--segment", NONFINITE + NEGATIVE + ["0"])
    add(["resonance", "REC"], "--draws", BAD_INTS + ["0", "1e12"])
    for lo, hi in [("nan", "60"), ("20", "inf"), ("-1", "60"), ("20", "1e308")]:
        cases.append(["resonance", "REC", "--band", lo, hi])
        cases.append(["rotation", "REC", "--band", lo, hi])
    add(["hp3", *out], "--distance", NONFINITE + NEGATIVE + ["0", "1e300", "0.01"])
    add(["hp3", *out], "--source-azimuth", NONFINITE)
    add(["hp3", *out], "--c", NONFINITE + NEGATIVE + ["0", "1e300"])
    add(["hp3", *out], "--seed", BAD_INTS + ["-1"])
    add(["rotation", "REC"], "--x-azimuth", NONFINITE)
    add(["rotation", "REC"], "--source-azimuth", NONFINITE)
    add(["calibration"], "--draws", BAD_INTS + ["0", "-1", "1e7"])
    add(["calibration"], "--distance", NONFINITE + NEGATIVE + ["0", "0.01"])
    add(["calibration"], "--seed", BAD_INTS + ["-1"])
    add(["response", "--inventory", "x.xml", *out], "--x-azimuth", NONFINITE)
    add(["response", "--inventory", "x.xml", *out], "--fit", ["", "vector", "auto,refit"])
    add(["response", "--inventory", "x.xml", *out], "--time", ["", "x", "2019-13-45", "1e400"])
    add(["fetch", *out], "--timeout", NONFINITE + NEGATIVE + ["0", "1e9"])
    cases.append(["fetch", *out, "--start", "2019-01-01"])
    return cases


def _set_cases() -> list[list[str]]:
    cases = []
    for name in STIFFNESSES:
        for v in BAD_STIFFNESS:
            cases.append(["modes", "--set", f"{name}={v}"])
    for name, values in BAD_FIELDS.items():
        for v in values:
            cases.append(["config", "--set", f"{name}={v}"])
    cases += [
        ["modes", "--set", "kh_g"],
        ["modes", "--set", "=1"],
        ["modes", "--set", ""],
        ["modes", "--preset", "nope"],
        ["modes", "--preset", ""],
        ["modes", "--preset", "fig13", "--config", "C.toml"],
        ["tf", "--n", "5", "--set", "q=1e-308"],
        ["invert", "mc", "--fx", "45", "--fy", "46", "--sigma-dir", "3"],
        ["invert", "mcmc", "--fx", "45", "--fy", "46", "--directions", "0", "90"],
        ["invert", "mcmc", "--fx", "45", "--fy", "46", "--per-foot"],
        ["invert", "mc", "--fx", "45", "--fy", "46", "--kh-range", "1e7", "1e4"],
        ["invert", "--fx", "45", "--fy", "46", "--method", "bogus"],
        ["invert", "mc", "--fx", "45", "--fy", "46", "--per-foot", "--plot", "p.png"],
        ["invert", "mcmc", "--fx", "45", "--fy", "46", "--plot", "p.png"],
        ["ground"],
        ["ground", "--rho", "1300"],
        ["bogus"],
        [],
        ["tf", "--json", "--csv", "x.csv"],
        ["modes", "--bogus"],
        ["sweep", "bogus"],
        ["level"],
        ["tilt", "0.08"],
    ]
    return cases


# configuration files (name -> bytes); {bad} files refused with the field named
TOML_FILES = {
    "q_text.toml": (b'q = "33"\n', "q"),
    "q_bool.toml": (b"q = true\n", "q"),
    "kh_bools.toml": (b"kh_g = [true, true, true]\n", "kh_g"),
    "kh_text.toml": (b'kh_g = ["1e5", "1e5", "1e5"]\n', "kh_g"),
    "kh_two.toml": (b"kh_g = [1e5, 2e5]\n", "kh_g"),
    "kh_table.toml": (b"[kh_g]\na = 1\n", "kh_g"),
    "kh_huge.toml": (b"kh_g = 1e308\n", "kh_g"),
    "kh_nan.toml": (b"kh_g = nan\n", "kh_g"),
    "q_small.toml": (b"q = 1e-308\n", "q"),
    "mass_date.toml": (b"total_mass_kg = 1979-05-27\n", "total_mass_kg"),
    "inertia_bool.toml": (
        b"total_inertia_kg_m2 = [[true, 0, 0], [0, 1, 0], [0, 0, 1]]\n",
        "inertia",
    ),
    "unknown.toml": (b"colour = 3\n", "colour"),
    "broken.toml": (b"q = = 3\n", "TOML"),
    "latin1.toml": ("# r\u00e9glage\nq = 33\n".encode("latin-1"), "UTF-8"),
    "binary.toml": (bytes(range(256)), "UTF-8"),
}
CSV_FILES = {
    "latin1.csv": ("# fr\u00e9quence\n10,1\n20,2\n".encode("latin-1"), "measured"),
    "one_column.csv": (b"10\n20\n", "measured"),
    "ragged.csv": (b"10,1\n20,2,3,4\n30\n", "measured"),
    "negative.csv": (b"-10,1\n20,2\n", "measured"),
    "inf.csv": (b"10,inf\n20,2\n", "measured"),
}


def _file_cases() -> list[list[str]]:
    cases = []
    for name in TOML_FILES:
        cases.append(["modes", "--config", name])
        cases.append(["config", "--config", name])
    for name in CSV_FILES:
        cases.append(["tf", "--n", "5", "--plot", "g.png", "--measured", name])
    cases += [
        ["modes", "--config", "missing.toml"],
        ["modes", "--config", "DIR"],
        ["tf", "--n", "5", "--layout", "missing.toml"],
        ["tf", "--n", "5", "--layout", "latin1.toml"],
        ["layout", "--layout", "binary.toml"],
        ["layout", "--layout", "q_text.toml"],
        ["tf", "--n", "5", "--plot", "g.png", "--measured", "missing.csv"],
        ["resonance", "missing.mseed"],
        ["resonance", "latin1.csv"],
        ["resonance", "DIR"],
        ["rotation", "missing"],
        ["rotation", "latin1.csv"],
        ["rotation", "DIR"],
        ["response", "--inventory", "missing.xml", "-o", "o.xml"],
        ["response", "--inventory", "latin1.csv", "-o", "o.xml"],
        ["resonance", "latin1.csv", "--inventory", "binary.toml"],
        ["reproduce", "--data", "missing", "-o", "REPORT"],
    ]
    return cases


def _output_cases() -> list[list[str]]:
    """Outputs that cannot be written: refused before anything is computed."""
    cases = []
    bad_files = ["", "DIR", "missing/x.out", "FILE/x.out", "/proc/seislvl-no/x.out", "new/"]
    bad_plots = [*bad_files, "x.xyz", "x.", "DIR/", "newdir/"]
    for p in bad_plots:
        cases.append(["sweep", "kh_g", "--n", "3", "--plot", p.replace(".out", ".png")])
        cases.append(["tf", "--n", "5", "--plot", p.replace(".out", ".png")])
        invert = ["invert", "mc", "--fx", "45", "--fy", "46", "--draws", "100", "--quiet"]
        cases.append([*invert, "--plot", p.replace(".out", ".png")])
        cases.append(["calibration", "--draws", "2", "--plot", p.replace(".out", ".png")])
        cases.append(["rotation", "REC", "--plot", p.replace(".out", ".png")])
        cases.append(["resonance", "REC", "--plot", p.replace(".out", ".png")])
    for p in bad_files:
        cases.append(["config", "-o", p.replace(".out", ".toml")])
        cases.append(["layout", "-o", p.replace(".out", ".toml")])
        cases.append(["tf", "--n", "5", "--csv", p.replace(".out", ".csv")])
        cases.append(["rotation", "REC", "-o", p.replace(".out", ".mseed")])
        cases.append(["response", "--inventory", "x.xml", "-o", p.replace(".out", ".xml")])
    for p in ["", "FILE", "FILE/sub", "/proc/seislvl-no"]:
        cases.append(["synth-noise", "--hours", "0.01", "-o", p])
        cases.append(["hp3", "-o", p])
        cases.append(["fetch", "-o", p])
        cases.append(["reproduce", "-o", p])
    cases.append(["reproduce", "-o", "DIR"])  # a folder holding other files: not replaced
    return cases


CASES = _number_cases() + _set_cases() + _file_cases() + _output_cases()


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    """A folder with the inputs the cases name (relative paths)."""
    monkeypatch.chdir(tmp_path)
    for name, (data, _) in {**TOML_FILES, **CSV_FILES}.items():
        (tmp_path / name).write_bytes(data)
    (tmp_path / "C.toml").write_text("q = 33\n")
    (tmp_path / "DIR").mkdir()
    (tmp_path / "DIR" / "keep.txt").write_text("mine\n")
    (tmp_path / "FILE").write_text("a file\n")
    (tmp_path / "REC").write_text("not a record\n")
    return tmp_path


def _snapshot(root) -> dict[str, bytes]:
    out = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for d in dirnames:
            out[os.path.relpath(os.path.join(dirpath, d), root) + "/"] = b""
        for f in filenames:
            p = os.path.join(dirpath, f)
            with open(p, "rb") as fh:
                out[os.path.relpath(p, root)] = fh.read()
    return out


def _run(capsys, argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def _assert_one_line_error(code, err, argv):
    lines = err.splitlines()
    assert code == 2, (argv, code, err)
    assert len(lines) == 1, (argv, err)
    assert lines[0].startswith("seislvl: error: "), (argv, err)
    assert "Traceback" not in err


def test_the_table_is_large():
    assert len(CASES) >= 500
    assert len({tuple(c) for c in CASES}) == len(CASES)


@pytest.mark.parametrize("chunk", range(8))
def test_bad_command_lines_exit_2_with_one_line(capsys, workdir, chunk):
    """Each bad command line: exit 2, one line on stderr, no traceback, no file written
    (the working folder, holding every input, is byte-identical afterwards)."""
    before = _snapshot(workdir)
    for argv in CASES[chunk::8]:
        code, _out, err = _run(capsys, argv)
        _assert_one_line_error(code, err, argv)
        assert _snapshot(workdir) == before, argv


def test_toml_type_errors_name_the_field(capsys, workdir):
    for name, (_, field) in TOML_FILES.items():
        code, _, err = _run(capsys, ["config", "--config", name])
        _assert_one_line_error(code, err, name)
        assert field in err, (name, err)
    for name, (_, field) in CSV_FILES.items():
        code, _, err = _run(capsys, ["tf", "--n", "5", "--plot", "g.png", "--measured", name])
        _assert_one_line_error(code, err, name)
        assert field in err, (name, err)


def test_number_errors_name_option_value_and_range(capsys):
    code, _, err = _run(capsys, ["tf", "--fmax", "1e308"])
    _assert_one_line_error(code, err, "fmax")
    assert "--fmax" in err and "'1e308'" in err and "<= 10000" in err
    code, _, err = _run(capsys, ["synth-noise", "--hours", "1000", "-o", "x"])
    _assert_one_line_error(code, err, "hours")
    assert "--hours" in err and "GiB" in err and "1000" in err
    code, _, err = _run(capsys, ["modes", "--set", "kh_g=1e308"])
    assert "kh_g[0]" in err and "1e+12" in err and "rigid" in err
    code, _, err = _run(capsys, ["invert", "mc", "--fx", "45", "--fy", "45", "--seed", "-1"])
    assert "--seed" in err and "'-1'" in err and ">= 0" in err


@pytest.mark.parametrize(
    "argv",
    [
        ["tf", "--n", "2", "--fmin", "0", "--fmax", "10000", "--json"],
        ["tf", "--n", "3", "--set", "q=1", "--json"],
        ["tf", "--n", "3", "--set", "q=inf", "--json"],
        ["modes", "--set", "kh_g=1e12", "--json"],
        ["modes", "--set", "c_g=0,inf,1e12", "--json"],
        ["modes", "--set", "kr_p=inf", "--json"],
        ["tf", "--n", "3", "--json", "--set", "kv_p=inf", "--set", "kh_p=inf", "--set",
         "kv_g=inf", "--set", "kh_g=inf", "--set", "c_g=inf"],
        ["sweep", "kh_g", "--n", "2", "--min", "1e4", "--max", "1e12", "--json"],
        ["level", "--tilt-x", "-15", "--tilt-y", "0", "--json"],
        ["tilt", "0.0755", "0.1345", "0.0755", "--json"],
        ["ground", "--E", "1e13", "--nu", "-0.99", "--radius", "1", "--json"],
        ["invert", "mc", "--fx", "45", "--fy", "46", "--draws", "1",
         "--seed", "9223372036854775807", "--quiet", "--json"],
        ["invert", "mc", "--fx", "45", "--fy", "46", "--draws", "1e3", "--quiet", "--json"],
    ],
)  # fmt: skip
def test_edge_values_that_are_valid_give_strict_json(capsys, argv):
    code, out, err = _run(capsys, argv)
    assert code == 0, err
    data = json.loads(out, parse_constant=lambda c: pytest.fail(f"{c} in JSON"))
    assert data


def test_all_rigid_is_the_rigid_ground_motion(capsys):
    rigid = ["--set", "kv_p=inf", "--set", "kh_p=inf", "--set", "kv_g=inf"]
    rigid += ["--set", "kh_g=inf", "--set", "c_g=inf"]
    code, out, _ = _run(capsys, ["tf", "--n", "4", *rigid, "--json"])
    data = json.loads(out)
    assert code == 0
    for o in range(3):  # platform x, y, z follow the ground x, y, z exactly
        for i in range(3):
            assert data["gain"][o][i] == pytest.approx([1.0 if o == i else 0.0] * 4, abs=1e-9)


_POSITIVE_OPTIONS = [
    (["tf"], "--fmax"),
    (["invert", "mc", "--fx", "45"], "--fy"),
    (["invert", "mc", "--fx", "45", "--fy", "46"], "--sigma"),
    (["ground"], "--E"),
    (["synth-noise", "-o", "x"], "--hours"),
    (["synth-noise", "-o", "x"], "--fs"),
    (["hp3", "-o", "x"], "--c"),
    (["resonance", "x"], "--segment"),
]


@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    where=st.sampled_from(_POSITIVE_OPTIONS),
    value=st.one_of(
        st.floats(max_value=0.0),
        st.sampled_from([math.inf, -math.inf, math.nan, 1e300]),
        st.text(alphabet=string.ascii_letters + " ,;", min_size=0, max_size=5),
    ),
)
def test_generated_bad_numbers_are_refused(capsys, where, value):
    prefix, option = where
    argv = [*prefix, option, value if isinstance(value, str) else repr(value)]
    code, _, err = _run(capsys, argv)
    _assert_one_line_error(code, err, argv)


@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    field=st.sampled_from([*STIFFNESSES, "q", "total_mass_kg", "leg_lengths_m", "cg_height_m",
                           "total_inertia_kg_m2", "leg_masses_kg", "kh_p"]),
    text=st.one_of(
        st.text(max_size=12),
        st.lists(
            st.one_of(st.floats().map(repr), st.text(max_size=3)),
            min_size=1,
            max_size=4,
        ).map(",".join),
    ),
)  # fmt: skip
def test_generated_set_values_never_crash(capsys, field, text):
    """Any text after FIELD= either gives a valid configuration (printed as TOML, exit 0) or
    one error line naming the field (exit 2)."""
    code, out, err = _run(capsys, ["config", "--set", f"{field}={text}"])
    if code == 0:
        import tomllib

        assert field in tomllib.loads(out) or field in ("leg_masses_kg", "kh_p")
        assert err == ""
    else:
        _assert_one_line_error(code, err, text)
        assert field in err


@settings(
    max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(data=st.binary(max_size=64))
def test_generated_config_files_never_crash(capsys, tmp_path, data):
    path = tmp_path / "c.toml"
    path.write_bytes(data)
    code, _out, err = _run(capsys, ["config", "--config", str(path)])
    if code != 0:
        _assert_one_line_error(code, err, data)
