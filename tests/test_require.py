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
