"""The optional-dependency helper of the tests (``conftest.require``): under ``CI=true`` a
missing module fails the test that needs it, elsewhere it skips it."""

import pytest
from conftest import require

MISSING = "seislvl_no_such_module_for_the_tests"


def test_an_installed_module_is_returned(monkeypatch):
    import json

    monkeypatch.setenv("CI", "true")
    assert require("json") is json


def test_a_missing_module_fails_under_ci(monkeypatch):
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match=MISSING):
        require(MISSING)


@pytest.mark.parametrize("ci", [None, "false", ""])
def test_a_missing_module_skips_elsewhere(monkeypatch, ci):
    if ci is None:
        monkeypatch.delenv("CI", raising=False)
    else:
        monkeypatch.setenv("CI", ci)
    with pytest.raises(pytest.skip.Exception, match=MISSING):
        require(MISSING)


def test_require_at_import_time_skips_the_module_outside_ci(tmp_path, monkeypatch):
    """A test module that calls ``require`` at its top is skipped as a whole when the module
    is missing (outside CI), instead of breaking the collection."""
    import subprocess
    import sys

    (tmp_path / "conftest.py").write_text(
        (__import__("pathlib").Path(__file__).parent / "conftest.py").read_text()
    )
    (tmp_path / "test_top.py").write_text(
        "from conftest import require\nrequire('no_such_module_xyz')\n\n"
        "def test_x():\n    assert False\n"
    )
    env = {k: v for k, v in __import__("os").environ.items() if k != "CI"}
    out = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(tmp_path)],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
    )
    assert out.returncode in (0, 5) and "1 skipped" in out.stdout, out.stdout + out.stderr
