"""Records read from disk: a file ObsPy reads, or channels of an SDS archive (the
``seislvl resonance`` inputs)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from seislvl.errors import ConfigError, DataError
from seislvl.io_safe import check_input_file

__all__ = ["read_record"]


def read_record(
    source: str | Path,
    *,
    sds_root: str | Path | None = None,
    start: str | None = None,
    end: str | None = None,
) -> Any:
    """A record as an ObsPy Stream.

    Parameters
    ----------
    source
        A file ObsPy reads (MiniSEED, SAC, ...); with ``sds_root``, the channels
        ``NET.STA.LOC.CHA`` (wildcards allowed).
    sds_root
        Root of an SDS archive (:class:`obspy.clients.filesystem.sds.Client`).
    start, end
        With ``sds_root``: the time span, anything :class:`obspy.UTCDateTime` reads.

    Returns
    -------
    obspy.Stream
        The traces read.

    Raises
    ------
    ConfigError
        For an archive without both times, a ``source`` that is not ``NET.STA.LOC.CHA`` with
        one, times ObsPy cannot read, or times given without an archive.
    DataError
        For a file ObsPy cannot read, or no data in the archive over the span.
    """
    import obspy

    if sds_root is None:
        if start is not None or end is not None:
            raise ConfigError("start/end", (start, end), "only with an SDS archive (sds_root)")
        check_input_file(source, "record")  # a FIFO or a folder would block ObsPy
        try:
            return obspy.read(str(source))
        except Exception as exc:  # ObsPy raises many types for unreadable files
            reason = " ".join(str(exc).split())[:200]
            raise DataError("record", str(source), f"a file ObsPy reads ({reason})") from None
    from obspy.clients.filesystem.sds import Client

    if not (start and end):
        raise ConfigError("start/end", (start, end), "both times, with an SDS archive")
    parts = str(source).split(".")
    if len(parts) != 4:
        raise ConfigError("seed_id", str(source), "NET.STA.LOC.CHA (wildcards allowed)")
    try:
        t1, t2 = obspy.UTCDateTime(start), obspy.UTCDateTime(end)
    except Exception as exc:  # ObsPy raises several types for bad times
        raise ConfigError("start/end", (start, end), f"times ObsPy reads ({exc})") from None
    st = Client(str(sds_root)).get_waveforms(*parts, t1, t2)
    if not st:
        raise DataError(
            "seed_id", str(source), f"channels with data in {sds_root} between {t1} and {t2}"
        )
    return st
