"""Where the InSight files are found: --data, SEISLVL_DATA, the repository fallback; and
`seislvl fetch` (FDSN, with the client replaced: no network is used)."""

from pathlib import Path

import pytest

from seislvl.cli import main
from seislvl.data import DATA_ENV, INSIGHT_FILES, data_file, find_data_dir
from seislvl.errors import ConfigError, DataError


def test_explicit_folder_then_environment_then_repository(tmp_path, monkeypatch):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / INSIGHT_FILES["sp_resp"]).write_text("x")
    monkeypatch.setenv(DATA_ENV, str(tmp_path / "b"))
    assert find_data_dir(tmp_path / "a").source == "--data"
    d = find_data_dir()
    assert d.source == DATA_ENV and d.path == tmp_path / "b"
    assert data_file(INSIGHT_FILES["sp_resp"]) == tmp_path / "b" / INSIGHT_FILES["sp_resp"]
    with pytest.raises(DataError, match="not in"):
        data_file(INSIGHT_FILES["sp_resp"], tmp_path / "a")
    with pytest.raises(ConfigError, match="--data"):
        find_data_dir(tmp_path / "missing")
    monkeypatch.setenv(DATA_ENV, str(tmp_path / "missing"))
    with pytest.raises(ConfigError, match=DATA_ENV):
        find_data_dir()
    monkeypatch.delenv(DATA_ENV)
    d = find_data_dir()
    repo = Path(__file__).resolve().parents[1]
    if d is not None:  # the development fallback: ../shared/data/insight beside the repository
        assert d.source == "repository"
        assert d.path == repo.parent / "shared" / "data" / "insight"


def test_repository_fallback_from_the_current_folder(tmp_path, monkeypatch):
    """Run from inside a checkout (even with the package installed elsewhere), the
    repository's ../shared/data/insight is found."""
    import seislvl.data

    repo = tmp_path / "checkout"
    (repo / "sub").mkdir(parents=True)
    (repo / "pyproject.toml").write_text("")
    shared = tmp_path / "shared" / "data" / "insight"
    shared.mkdir(parents=True)
    monkeypatch.delenv(DATA_ENV, raising=False)
    monkeypatch.setattr(seislvl.data, "__file__", str(tmp_path / "venv" / "x" / "data.py"))
    monkeypatch.chdir(repo / "sub")
    d = find_data_dir()
    assert d is not None and d.path == shared and d.source == "repository"
    monkeypatch.chdir(tmp_path)
    assert find_data_dir() is None
    with pytest.raises(DataError, match="--data DIR or SEISLVL_DATA"):
        data_file("XB.ELYSE.03.BH_inventory.xml")


def test_fetch_command_writes_the_inventory_and_waveforms(capsys, tmp_path, monkeypatch):
    import obspy
    import obspy.clients.fdsn

    calls = {}
    inv = obspy.read_inventory()  # ObsPy's example inventory stands in for the download
    st = obspy.read()

    class FakeClient:
        def __init__(self, base_url, timeout):
            calls["init"] = (base_url, timeout)

        def get_stations(self, **kwargs):
            calls["stations"] = kwargs
            return inv

        def get_waveforms(self, *args):
            calls["waveforms"] = args
            return st

    monkeypatch.setattr(obspy.clients.fdsn, "Client", FakeClient)
    code = main(
        ["fetch", "-o", str(tmp_path), "--start", "2019-05-22T23:19:27", "--end",
         "2019-05-23T02:24:23"]
    )  # fmt: skip
    out = capsys.readouterr().out
    assert code == 0
    assert (tmp_path / "XB.ELYSE.03.BH_inventory.xml").exists()
    assert (tmp_path / "XB.ELYSE.03.BH_raw.mseed").exists()
    assert calls["init"] == ("IPGP", 60.0)
    assert calls["stations"]["level"] == "response" and calls["stations"]["channel"] == "BH?"
    assert calls["waveforms"][:4] == ("XB", "ELYSE", "03", "BH?")
    assert f"{DATA_ENV}={tmp_path}" in out

    class Offline(FakeClient):
        def __init__(self, base_url, timeout):
            raise ConnectionError("Temporary failure in name resolution\nmore text")

    monkeypatch.setattr(obspy.clients.fdsn, "Client", Offline)
    assert main(["fetch", "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("seislvl: error: network:") and "name resolution" in err  # not the name
    assert len(err.strip().splitlines()) == 1
    assert main(["fetch", "-o", str(tmp_path), "--start", "2019-05-22"]) == 2
    assert "--start/--end" in capsys.readouterr().err


def test_reproduce_refuses_a_missing_data_folder(capsys, tmp_path, monkeypatch):
    assert main(["reproduce", "-o", str(tmp_path), "--data", str(tmp_path / "none")]) == 2
    assert "--data" in capsys.readouterr().err
    monkeypatch.setenv(DATA_ENV, str(tmp_path / "none"))
    assert main(["reproduce", "-o", str(tmp_path), "--quick"]) == 2
    assert DATA_ENV in capsys.readouterr().err
