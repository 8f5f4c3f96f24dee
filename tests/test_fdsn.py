"""Metadata and waveforms from an FDSN data centre (the client is replaced: no network)."""

import pytest

from seislvl.errors import DataError


def test_fetch_inventory_asks_the_data_centre(monkeypatch):
    """The FDSN request carries the channel and asks for responses; failures become
    ConfigError (no network is used: the client is replaced)."""
    import obspy.clients.fdsn

    from seislvl.response import fetch_inventory

    calls = {}

    class FakeClient:
        def __init__(self, base_url, timeout):
            calls["init"] = (base_url, timeout)

        def get_stations(self, **kwargs):
            calls["query"] = kwargs
            return "inventory"

    monkeypatch.setattr(obspy.clients.fdsn, "Client", FakeClient)
    assert fetch_inventory(channel="BHU") == "inventory"
    assert calls["init"][0] == "IPGP"
    assert calls["query"] == {
        "network": "XB",
        "station": "ELYSE",
        "location": "03",
        "channel": "BHU",
        "level": "response",
    }

    class Unreachable(FakeClient):
        def get_stations(self, **kwargs):
            raise ConnectionError("no route to host")

    monkeypatch.setattr(obspy.clients.fdsn, "Client", Unreachable)
    with pytest.raises(DataError, match=r"^network: .*no route to host"):
        fetch_inventory()
