"""Command line reliability: one error boundary, checked inputs, atomic outputs."""

import json
import os
from pathlib import Path

import numpy as np
import pytest

from seislvl.cli import main
from seislvl.errors import ConfigError, DataError, SolverError
from seislvl.model import eigenmodes, get_preset, load_config


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def _one_error_line(code, out, err):
    lines = err.splitlines()
    return code == 2 and len(lines) == 1 and lines[0].startswith("seislvl: error: ")


@pytest.mark.parametrize(
    "exc",
    [
        OSError(30, "Read-only file system", "x.png"),
        OSError(28, "No space left on device"),
        UnicodeDecodeError("utf-8", b"\xff", 0, 1, "invalid start byte"),
        MemoryError("Unable to allocate 15.6 GiB"),
        ConfigError("kh_g", -1.0, "> 0"),
        DataError("record", "x.mseed", "a readable MiniSEED file"),
        SolverError("eigenmodes: the eigenproblem failed"),
    ],
)
def test_refusals_end_as_one_line_with_exit_2(capsys, monkeypatch, exc):
    """What the package refuses on purpose (its own errors), files that cannot be read or
    written, text that is not UTF-8 and lack of memory: one line, exit 2, no traceback, and
    the warnings raised on the way are not shown."""

    def fail(*args, **kwargs):
        import warnings

        warnings.warn("overflow encountered in multiply", RuntimeWarning, stacklevel=1)
        raise exc

    monkeypatch.setattr("seislvl.model.eigenmodes", fail)
    code, out, err = run(capsys, "modes")
    assert _one_error_line(code, out, err), err
    assert "Traceback" not in err and "RuntimeWarning" not in err


@pytest.mark.parametrize(
    "exc",
    [
        np.linalg.LinAlgError("Eigenvalues did not converge"),
        ValueError("Format 'xyz' is not supported"),
        FloatingPointError("overflow"),
        KeyError("horizontal_hz"),
        IndexError("index 3 is out of bounds"),
    ],
)
def test_anything_else_is_an_internal_error_with_exit_1(capsys, monkeypatch, exc):
    """An exception the package did not raise on purpose is a bug: it is not dressed up as
    bad input.  One line asking for a report, exit 1; ``--debug`` (anywhere on the line)
    adds the traceback."""

    def fail(*args, **kwargs):
        raise exc

    monkeypatch.setattr("seislvl.model.eigenmodes", fail)
    code, _, err = run(capsys, "modes")
    lines = err.splitlines()
    assert code == 1 and len(lines) == 1, err
    assert lines[0].startswith("seislvl: internal error: " + type(exc).__name__)
    assert "please report" in lines[0] and "--debug" in lines[0]
    code, _, err = run(capsys, "modes", "--debug")
    assert code == 1 and "Traceback (most recent call last)" in err
    assert err.splitlines()[-1].startswith("seislvl: internal error: ")
    code, _, err = run(capsys, "--debug", "modes")
    assert code == 1 and "Traceback" in err


def test_debug_does_not_change_a_successful_run(capsys):
    plain = run(capsys, "modes", "--preset", "fig13", "--json")
    debug = run(capsys, "modes", "--preset", "fig13", "--json", "--debug")
    assert plain[0] == debug[0] == 0 and plain[1] == debug[1]


def test_warnings_are_shown_when_the_command_succeeds(capsys, monkeypatch):
    import warnings

    real = eigenmodes

    def noisy(*args, **kwargs):
        warnings.warn("a warning on the way", UserWarning, stacklevel=1)
        return real(*args, **kwargs)

    monkeypatch.setattr("seislvl.model.eigenmodes", noisy)
    code, out, err = run(capsys, "modes", "--json")
    assert code == 0 and json.loads(out) and "a warning on the way" in err
    # one line, with the category and the place of a warning raised outside the package
    assert err.splitlines() == [
        f"seislvl: warning: UserWarning: a warning on the way (at {Path(__file__).name}:"
        f"{noisy.__code__.co_firstlineno + 1})"
    ]


def test_the_packages_own_warnings_are_one_plain_line(capsys, monkeypatch):
    """A warning the package raises on purpose (here as from seislvl.records.tracking) reads
    ``seislvl: warning: MESSAGE``, its newlines folded, without the source line; NumPy's
    floating-point warnings keep their category and place even from the package's code."""
    import warnings

    import seislvl.records.tracking as tracking

    real = eigenmodes

    def noisy(*args, **kwargs):
        warnings.warn_explicit(
            "2 of 4 sub-windows left out:\n  flagged", UserWarning, tracking.__file__, 146
        )
        warnings.warn_explicit("overflow encountered", RuntimeWarning, tracking.__file__, 150)
        return real(*args, **kwargs)

    monkeypatch.setattr("seislvl.model.eigenmodes", noisy)
    code, _, err = run(capsys, "modes", "--json")
    assert code == 0
    assert err.splitlines() == [
        "seislvl: warning: 2 of 4 sub-windows left out: flagged",
        "seislvl: warning: RuntimeWarning: overflow encountered (at tracking.py:150)",
    ]


def test_json_has_no_nan_or_inf(capsys):
    from seislvl.cli.emit import print_json

    print_json({"a": [1.0, float("nan"), np.float64("inf")], "b": {"c": -np.inf}, "d": 2})
    out = capsys.readouterr().out
    data = json.loads(out, parse_constant=lambda c: pytest.fail(f"{c} in JSON"))
    assert data["a"] == [1.0, None, None] and data["b"]["c"] is None and data["d"] == 2
    assert data["null_values"] == {
        "a": "written as null: 1 NaN, 1 inf",
        "b.c": "written as null: 1 -inf",
    }


def test_csv_written_whole_or_not_at_all(capsys, tmp_path, monkeypatch):
    """A full disk half-way through the CSV: one line, the previous file intact, no
    temporary file left."""
    import errno

    csv = tmp_path / "t.csv"
    csv.write_text("previous\n")

    def half_write(fname, *args, **kwargs):
        with open(fname, "w") as fh:
            fh.write("freq_hz,gain\n1,")
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(np, "savetxt", half_write)
    code, out, err = run(capsys, "tf", "--n", "5", "--csv", str(csv))
    assert _one_error_line(code, out, err) and "--csv" in err and "No space left" in err
    assert csv.read_text() == "previous\n" and sorted(os.listdir(tmp_path)) == ["t.csv"]
    monkeypatch.undo()
    code, _, _ = run(capsys, "tf", "--n", "5", "--csv", str(csv))
    assert code == 0 and csv.read_text().startswith("freq_hz,")
    assert sorted(os.listdir(tmp_path)) == ["t.csv"]


@pytest.mark.parametrize("bad", ["", "DIR", "x.xyz", "x.", "missing/x.png", "FILE/x.png"])
def test_plot_paths_refused_before_computing(capsys, tmp_path, monkeypatch, bad):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "DIR").mkdir()
    (tmp_path / "FILE").write_text("x")
    called = []
    monkeypatch.setattr(
        "seislvl.frequency.transfer.frequency_response", lambda *a, **k: called.append(1)
    )
    code, out, err = run(capsys, "tf", "--plot", bad)
    assert _one_error_line(code, out, err) and "--plot" in err and not called
    assert sorted(os.listdir(tmp_path)) == ["DIR", "FILE"]


def test_plot_without_extension_is_png(capsys, tmp_path):
    code, _, _ = run(capsys, "tf", "--n", "5", "--plot", str(tmp_path / "fig"))
    assert code == 0 and os.listdir(tmp_path) == ["fig.png"]
    assert (tmp_path / "fig.png").read_bytes()[:4] == b"\x89PNG"


def test_config_output_is_atomic_and_checked(capsys, tmp_path):
    target = tmp_path / "c.toml"
    code, out, err = run(capsys, "config", "-o", str(target), "--set", "q=0.5")
    assert _one_error_line(code, out, err) and "q: invalid value 0.5" in err
    assert not target.exists()
    code, out, err = run(capsys, "config", "-o", str(tmp_path))
    assert _one_error_line(code, out, err) and "existing folder" in err
    code, _, _ = run(capsys, "config", "-o", str(target))
    assert code == 0 and load_config(target) == get_preset("fig13").config
    assert os.listdir(tmp_path) == ["c.toml"]
    assert oct(target.stat().st_mode & 0o777) != "0o600"  # not the temporary file's mode


def test_synth_noise_folder_is_written_whole(capsys, tmp_path, monkeypatch):
    """A failure after the first MiniSEED file: nothing appears in the output folder (other
    files there are kept)."""
    import seislvl.records.synthetic as synthetic

    out_dir = tmp_path / "rec"
    out_dir.mkdir()
    (out_dir / "notes.txt").write_text("mine\n")
    real = synthetic.lab_record_blocks

    def fail_half_way(*args, **kwargs):
        blocks = real(*args, **kwargs)
        yield next(blocks)  # one block written, then the disk fills
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(synthetic, "lab_record_blocks", fail_half_way)
    code, out, err = run(
        capsys, "synth-noise", "--hours", "0.02", "-o", str(out_dir), "--seed", "1"
    )
    assert _one_error_line(code, out, err) and "No space left" in err
    assert os.listdir(out_dir) == ["notes.txt"]
    monkeypatch.setattr(synthetic, "lab_record_blocks", real)
    code, out, _ = run(capsys, "synth-noise", "--hours", "0.01", "-o", str(out_dir))
    assert code == 0 and sorted(os.listdir(out_dir)) == ["LVL.mseed", "REF.mseed", "notes.txt"]
    assert str(out_dir / "LVL.mseed") in out


def test_report_is_written_whole_or_not_at_all(capsys, tmp_path, monkeypatch):
    import seislvl.report.build as report
    from seislvl.errors import SolverError

    out_dir = tmp_path / "rep"

    def failing(rep, quick, data_dir):
        (rep.out_dir / "fig.png").write_bytes(b"half")
        raise SolverError("section failed")

    def quick_build(rep, quick, data_dir):
        rep.results["quick"] = quick
        rep.write()
        return rep

    monkeypatch.setattr(report, "_build", failing)
    code, out, err = run(capsys, "reproduce", "-o", str(out_dir))
    assert _one_error_line(code, out, err) and not out_dir.exists()
    assert os.listdir(tmp_path) == []
    monkeypatch.setattr(report, "_build", quick_build)
    code, out, _ = run(capsys, "reproduce", "-o", str(out_dir), "--quick")
    assert code == 0 and sorted(os.listdir(out_dir)) == [
        ".seislvl-report.json",
        "index.html",
        "results.json",
    ]
    assert str(out_dir / "index.html") in out
    before = (out_dir / "results.json").read_text()
    monkeypatch.setattr(report, "_build", failing)
    code, _, _ = run(capsys, "reproduce", "-o", str(out_dir))
    assert code == 2 and (out_dir / "results.json").read_text() == before
    assert sorted(os.listdir(tmp_path)) == ["rep"]  # no temporary sibling left
    other = tmp_path / "mine"
    other.mkdir()
    (other / "thesis.tex").write_text("keep me\n")
    code, out, err = run(capsys, "reproduce", "-o", str(other))
    assert _one_error_line(code, out, err) and "previous report" in err
    assert os.listdir(other) == ["thesis.tex"]


def test_invert_directions_reach_the_inversion(capsys):
    """--directions add the azimuth misfit: the accepted set changes (shared ground with the
    unequal legs of Fig. 14, and per foot); --sigma-dir alone is refused."""
    base = ["invert", "mc", "--preset", "fig14", "--fx", "26", "--fy", "30", "--draws", "20000"]
    base += ["--quiet", "--json"]

    def accepted(*extra):
        code, out, err = run(capsys, *base, *extra)
        assert code == 0, err
        return json.loads(out)

    plain = accepted()
    far = accepted("--directions", "130", "40")
    assert "directions_deg" not in plain and far["directions_deg"] == [130.0, 40.0]
    assert far["n_accepted"] != plain["n_accepted"] and far["chi2_min"] > plain["chi2_min"]
    assert accepted("--directions", "130", "40", "--sigma-dir", "20") != far
    foot = accepted("--per-foot")
    foot_dir = accepted("--per-foot", "--directions", "0", "90")
    assert foot_dir["best"] != foot["best"] and foot_dir["n_accepted"] != foot["n_accepted"]
    code, out, err = run(capsys, *base, "--sigma-dir", "3")
    assert _one_error_line(code, out, err) and "--sigma-dir" in err and "--directions" in err
    mcmc = ["invert", "mcmc", *base[2:-4], "--quiet", "--json"]  # no --draws: an mc option
    code, out, err = run(capsys, *mcmc, "--directions", "0", "90")
    assert _one_error_line(code, out, err) and "--directions" in err


@pytest.mark.parametrize(
    "command", [["invert", "mc"], ["invert", "mcmc"], ["synth-noise"], ["hp3"], ["calibration"]]
)
def test_seed_help_gives_the_default(capsys, command):
    with pytest.raises(SystemExit):
        main([*command, "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "--seed" in out and "default 0" in out and ">= 0" in out


def test_read_only_folder_refused_before_computing(capsys, tmp_path, monkeypatch):
    """A folder the user may not write to is refused before any computing.  Root may write
    anywhere (CI runs as root), so the permission is taken away through os.access, which is
    what the check asks."""
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    real_access = os.access

    def access(path, mode, *a, **k):
        if Path(path) == ro and mode & os.W_OK:
            return False
        return real_access(path, mode, *a, **k)

    monkeypatch.setattr(os, "access", access)
    try:
        code, out, err = run(capsys, "tf", "--csv", str(ro / "t.csv"))
        assert _one_error_line(code, out, err) and "not writable" in err
        assert not list(ro.iterdir())
    finally:
        ro.chmod(0o700)


def test_reproduce_one_section(capsys, tmp_path):
    """``reproduce --section NAME`` builds only the named sections (the metadata says which)
    and an unknown name is one error line naming the valid ones, with nothing written."""
    out_dir = tmp_path / "rep"
    code, out, err = run(capsys, "reproduce", "--section", "ground", "table1", "-o", str(out_dir))
    assert code == 0, err
    res = json.loads((out_dir / "results.json").read_text())
    assert res["metadata"]["sections"] == ["table1", "ground"]  # report order
    assert "poulos_davis" in res and "inversion" not in res
    assert f"wrote {out_dir / 'index.html'}" in out
    code, out, err = run(capsys, "reproduce", "--section", "ladder", "-o", str(out_dir))
    assert code == 0 and f"wrote {out_dir / 'fig10_ladder.png'}: figure" in out
    bad = tmp_path / "bad"
    code, out, err = run(capsys, "reproduce", "--section", "nope", "-o", str(bad))
    assert _one_error_line(code, out, err) and "layout-sensitivity" in err
    assert not bad.exists()


def test_synth_noise_into_a_file_system_without_storage(capsys):
    """/proc has no storage: the folder is refused as such, not as short of space."""
    code, out, err = run(capsys, "synth-noise", "--hours", "0.01", "-o", "/proc/seislvl-rec")
    assert _one_error_line(code, out, err) and "stores nothing" in err


def test_rotation_marks_implausible_six_channel_records_not_reliable(capsys, tmp_path):
    """A six-channel record with SP2's sign flipped, or with the VBBs in nm/s^2 beside SPs in
    m/s^2, once gave 0.7 / 1.8 m/s in the ground frame marked reliable (the truth: 150 m/s).
    Now both are not reliable with the failing check, its value and its limit, in the text
    and the JSON; the command succeeds (exit 0).  A dead channel is still refused (exit 2)."""
    import obspy

    assert main(["hp3", "--seed", "1", "-o", str(tmp_path / "hp3")]) == 0
    capsys.readouterr()
    st = obspy.read(str(tmp_path / "hp3" / "six_sensors.mseed"))
    flipped, mixed, dead = st.copy(), st.copy(), st.copy()
    flipped.select(location="65", channel="HHV")[0].data *= -1
    for tr in mixed.select(location="02"):
        tr.data *= 1e9
    dead[3].data[:] = 0.0
    cases = {"flipped": flipped, "mixed": mixed, "dead": dead}
    for name, stream in cases.items():
        stream.write(str(tmp_path / f"{name}.mseed"), format="MSEED", encoding="FLOAT64")
    expect = {
        "flipped": ("rigid-body residual 0.85 > 0.3", 0.68),
        "mixed": ("channel RMS ratio 1.9e+09 > 1e+05", 1.8),
    }
    for name, (words, c) in expect.items():
        code, out, err = run(capsys, "rotation", str(tmp_path / f"{name}.mseed"), "--json")
        assert code == 0, err
        d = json.loads(out)
        assert d["ground"]["c_m_s"] == pytest.approx(c, rel=0.05)
        assert d["ground"]["reliable"] is False and d["sensors"]["reliable"] is False
        assert d["ground"]["problem"].startswith(words) and not d["plausibility"]["passed"]
        assert "outside the physical range 20-10000 m/s" in d["ground"]["problem"]
        code, out, _ = run(capsys, "rotation", str(tmp_path / f"{name}.mseed"))
        assert code == 0 and f"(not a phase velocity: {words}" in out
        assert "plausibility of the channels (30-40 Hz): " in out and "failed: " + words in out
    code, out, err = run(capsys, "rotation", str(tmp_path / "dead.mseed"))
    assert _one_error_line(code, out, err) and "a constant (dead) channel" in err


def test_rotation_help_states_the_plausibility_limits(capsys):
    """The help gives the library's limits (written out: the parser loads no numerics)."""
    from seislvl.rotation import plausibility as p

    with pytest.raises(SystemExit):
        main(["rotation", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "marked reliable only if it is physically plausible" in out
    lo, hi = p.PLAUSIBLE_C_M_S
    for text in (
        f"c within {lo:g}-{hi:g} m/s",
        f"over {100 * p.MAX_FLAT_FRACTION:g} % of the record",
        f"({100 * p.MAX_CLIPPED_FRACTION:g} % of its samples at its extremes)",
        f"within a ratio of {p.MAX_RMS_RATIO:.0e}",
        f"most {p.MAX_RIGID_RESIDUAL:g}:",
    ):
        assert text in out, text
