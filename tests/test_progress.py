"""Progress on standard error (seislvl.progress): bars only where asked or on a terminal."""

import time

from seislvl.cli import main
from seislvl.progress import elapsed, progress_bar, show_progress


def test_an_elapsed_bar_ticks_while_the_block_runs_and_is_removed(capsys):
    with elapsed("[3/14] inversion", progress=True):
        time.sleep(1.3)
    err = capsys.readouterr().err
    assert "[3/14] inversion" in err and "1s" in err.replace(" ", "")


def test_no_bar_when_off_or_not_a_terminal(capsys):
    with elapsed("quiet", progress=False):
        time.sleep(1.1)
    with elapsed("not a terminal"):  # pytest's standard error is not a terminal
        time.sleep(1.1)
    assert capsys.readouterr().err == "" and not show_progress(None)
    assert list(progress_bar(range(3), progress=False)) == [0, 1, 2]


def test_reproduce_quiet_turns_the_bars_off(monkeypatch, tmp_path):
    seen = {}

    def fake(out, **kw):
        seen.update(kw)
        raise SystemExit(0)

    monkeypatch.setattr("seislvl.report.reproduce", fake)
    for argv, expected in ((["--quiet"], False), ([], None)):
        try:
            main(["reproduce", "--quick", "-o", str(tmp_path / "r"), *argv])
        except SystemExit:
            pass
        assert seen["progress"] is expected
