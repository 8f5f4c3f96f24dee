"""Channel metadata and raw waveforms from an FDSN data centre (ObsPy's FDSN client; needs
network access).  The InSight SEIS products (network XB, station ELYSE) are served by IPGP
and IRIS."""

from __future__ import annotations

import math
from typing import Any

from seislvl.errors import ConfigError, DataError

__all__ = ["fetch_inventory", "fetch_waveforms"]


def _fdsn_client(data_centre: str, timeout_s: float) -> Any:
    from obspy.clients.fdsn import Client

    if not (math.isfinite(timeout_s) and timeout_s > 0):
        raise ConfigError("timeout_s", timeout_s, "> 0 seconds")
    try:
        return Client(data_centre, timeout=timeout_s)
    except Exception as exc:  # unknown name, unreachable host, bad URL
        raise DataError(
            "FDSN data centre", data_centre, f"a reachable FDSN service ({_one_line(exc)})"
        ) from None


def _one_line(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {' '.join(str(exc).split())}"[:300]


def fetch_inventory(
    *,
    network: str = "XB",
    station: str = "ELYSE",
    location: str = "03",
    channel: str = "BH?",
    data_centre: str = "IPGP",
    timeout_s: float = 60.0,
) -> Any:
    """Fetch channel metadata with responses from an FDSN data centre (needs network access).

    The InSight SEIS products (network XB, station ELYSE) are served by IPGP and IRIS, with
    ObsPy's FDSN client (``obspy.clients.fdsn.Client.get_stations``, ``level="response"``).

    Parameters
    ----------
    network, station, location, channel : str
        SEED codes (default ``XB.ELYSE.03.BH?``, the VBB 20 sps channels).
    data_centre : str, default "IPGP"
        Name or URL of the FDSN service (ObsPy's ``Client``).
    timeout_s : float, default 60.0
        Timeout of the request [s].

    Returns
    -------
    obspy.Inventory
        The channels with their responses.

    Raises
    ------
    ConfigError
        For a timeout that is not a positive number.
    DataError
        If the data centre cannot be reached or has no such channel (one line).
    """
    client = _fdsn_client(data_centre, timeout_s)
    try:
        return client.get_stations(
            network=network, station=station, location=location, channel=channel, level="response"
        )
    except Exception as exc:  # connection, HTTP and 'no data' errors all end here
        raise DataError(
            "FDSN request",
            f"{data_centre}: {network}.{station}.{location}.{channel}",
            f"a reachable data centre serving that channel ({_one_line(exc)})",
        ) from None


def fetch_waveforms(
    starttime: Any,
    endtime: Any,
    *,
    network: str = "XB",
    station: str = "ELYSE",
    location: str = "03",
    channel: str = "BH?",
    data_centre: str = "IPGP",
    timeout_s: float = 60.0,
) -> Any:
    """Fetch raw waveforms (counts) from an FDSN data centre (needs network access).

    ``starttime``/``endtime`` are anything ``obspy.UTCDateTime`` reads (e.g. the S0173a record
    of the shared data: 2019-05-22T23:19:27 to 2019-05-23T02:24:23).

    Parameters
    ----------
    starttime, endtime : obspy.UTCDateTime or str
        Start and end of the record (UTC).
    network, station, location, channel : str
        SEED codes (default ``XB.ELYSE.03.BH?``, the VBB 20 sps channels).
    data_centre : str, default "IPGP"
        Name or URL of the FDSN service (ObsPy's ``Client``).
    timeout_s : float, default 60.0
        Timeout of the request [s].

    Returns
    -------
    obspy.Stream
        The raw traces [counts].

    Raises
    ------
    ConfigError
        For unreadable times, an end before the start or a bad timeout.
    DataError
        For an unreachable data centre or no data (one line).
    """
    import obspy

    try:
        t1, t2 = obspy.UTCDateTime(starttime), obspy.UTCDateTime(endtime)
    except Exception as exc:  # ObsPy raises several types for bad times
        raise ConfigError("start/end", (starttime, endtime), f"times ({_one_line(exc)})") from None
    if not t2 > t1:
        raise ConfigError("start/end", (str(t1), str(t2)), "end after start")
    client = _fdsn_client(data_centre, timeout_s)
    try:
        return client.get_waveforms(network, station, location, channel, t1, t2)
    except Exception as exc:  # connection, HTTP and 'no data' errors all end here
        raise DataError(
            "FDSN request",
            f"{data_centre}: {network}.{station}.{location}.{channel} {t1} - {t2}",
            f"a reachable data centre serving that data ({_one_line(exc)})",
        ) from None
