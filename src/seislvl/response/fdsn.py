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
        from obspy.clients.fdsn.header import URL_MAPPINGS

        if _offline(exc) or data_centre.upper() in URL_MAPPINGS:  # a known name: the network
            raise DataError(
                "network",
                f"no connection to {data_centre} ({_one_line(exc)})",
                "network access to the FDSN service (this machine may be offline; the shared "
                "InSight files need none: --data DIR or SEISLVL_DATA)",
            ) from None
        raise DataError(
            "FDSN data centre", data_centre, f"a name or URL ObsPy knows ({_one_line(exc)})"
        ) from None


def _request_failed(exc: BaseException, data_centre: str, what: str, wanted: str) -> DataError:
    """A failed request as one line: the network when the connection failed (the machine may
    be offline), else the request (no such data, an HTTP error)."""
    if _offline(exc):
        return DataError(
            "network",
            f"no connection to {data_centre} while requesting {what} ({_one_line(exc)})",
            "network access to the FDSN service (this machine may be offline; the shared "
            "InSight files need none: --data DIR or SEISLVL_DATA)",
        )
    return DataError("FDSN request", f"{data_centre}: {what}", f"{wanted} ({_one_line(exc)})")


def _one_line(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {' '.join(str(exc).split())}"[:300]


#: Words of the errors ObsPy passes on when the network, not the name, is the problem.
_OFFLINE_WORDS = (
    "timed out", "name or service not known", "temporary failure in name resolution",
    "network is unreachable", "connection refused", "no route to host", "urlopen error",
    "nodename nor servname", "failed to establish", "connection reset",
)  # fmt: skip


def _offline(exc: BaseException) -> bool:
    """Whether ``exc`` (or what it wraps) says the network failed: a socket or URL error, a
    timeout or a failed name lookup."""
    seen: BaseException | None = exc
    while seen is not None:
        if isinstance(seen, OSError | TimeoutError):
            return True
        if any(w in str(seen).lower() for w in _OFFLINE_WORDS):
            return True
        seen = seen.__cause__ or seen.__context__
    return False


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
        what = f"{network}.{station}.{location}.{channel}"
        raise _request_failed(exc, data_centre, what, "a data centre with that channel") from None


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
        what = f"{network}.{station}.{location}.{channel} {t1} - {t2}"
        raise _request_failed(exc, data_centre, what, "a data centre serving that data") from None
