"""How large a synthetic lab record may be (:func:`seislvl.records.write_lab_record`): a bound on
its samples, and the free space of the disk it goes to."""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

from seislvl.defaults import LAB_RECORD_BYTES_PER_SAMPLE, LAB_RECORD_MAX_SAMPLES
from seislvl.errors import ConfigError

__all__ = [
    "LAB_RECORD_BYTES_PER_SAMPLE",
    "LAB_RECORD_MAX_SAMPLES",
    "check_lab_record_size",
    "warn_above_nyquist",
]

#: Share of the free space a record may take.
_FREE_SHARE = 0.9


def check_lab_record_size(
    directory: str | Path, *, hours: float, fs_hz: float, rate_name: str = "fs_hz"
) -> float:
    """Refuse a synthetic lab record too long, too short or too big for its disk.

    Too long: more than :data:`LAB_RECORD_MAX_SAMPLES` per channel; too short: fewer than two
    samples; too big: more than 90 % of the free space of the disk it would go to.

    Parameters
    ----------
    directory : str or pathlib.Path
        The folder the record would be written into (it, or the nearest folder above it that
        exists, gives the disk).
    hours : float
        Record length [h].
    fs_hz : float
        Sampling rate [Hz].
    rate_name : str, default "fs_hz"
        How the sampling rate is named in the messages (the command line: ``--fs``).

    Returns
    -------
    float
        The MiniSEED the record would write [bytes] (about
        :data:`LAB_RECORD_BYTES_PER_SAMPLE` per sample per channel).

    Raises
    ------
    ConfigError
        Field ``hours`` for too many or fewer than two samples; field ``directory`` for a file
        system that stores nothing (``/proc``) or more than 90 % of its free space.

    References
    ----------
    .. [1] Fayon, L. et al. (2018), Space Sci. Rev. 214:119 (Sect. 3.3).

    Examples
    --------
    >>> from seislvl.records import check_lab_record_size
    >>> check_lab_record_size(".", hours=0.25, fs_hz=200.0) / 2**20
    8.41...
    """
    samples = hours * 3600.0 * fs_hz
    if samples > LAB_RECORD_MAX_SAMPLES:
        gib = samples * LAB_RECORD_BYTES_PER_SAMPLE / 2**30
        longest = LAB_RECORD_MAX_SAMPLES / (3600.0 * fs_hz)
        most_gib = LAB_RECORD_MAX_SAMPLES * LAB_RECORD_BYTES_PER_SAMPLE / 2**30
        raise ConfigError(
            "hours",
            hours,
            f"<= {longest:.3g} h at {rate_name} {fs_hz:g} ({LAB_RECORD_MAX_SAMPLES:.1e} samples "
            f"per channel, about {most_gib:.1f} GiB of MiniSEED; {hours:g} h would write about "
            f"{gib:.3g} GiB)",
        )
    if samples < 2:
        raise ConfigError("hours", hours, f"at least two samples at {rate_name} {fs_hz:g}")
    need = samples * LAB_RECORD_BYTES_PER_SAMPLE
    where = Path(directory)
    while not where.exists() and where != where.parent:  # made with parents=True
        where = where.parent
    free = shutil.disk_usage(where)
    if free.total == 0:  # /proc, /sys: a file system without storage
        raise ConfigError(
            "directory", str(directory), "a folder on a disk (this one stores nothing)"
        )
    if need > _FREE_SHARE * free.free:
        raise ConfigError(
            "directory",
            str(directory),
            f"a folder with room for {need / 2**30:.3g} GiB ({free.free / 2**30:.3g} GiB free)",
        )
    return need


def warn_above_nyquist(config: Any, fs_hz: float) -> str | None:
    """Warn when the configuration's horizontal resonances lie above the Nyquist frequency of
    a record sampled at ``fs_hz``: the record cannot hold them (Sect. 6), and picking in it
    is refused (:func:`seislvl.records.check_band`).

    Parameters
    ----------
    config : LVLConfig
        The configuration the record is made with.
    fs_hz : float
        Sampling rate [Hz].

    Returns
    -------
    str or None
        The warning's text (also raised as a :class:`UserWarning`), or None.
    """
    import warnings

    from seislvl.model import eigenmodes

    pair = eigenmodes(config).horizontal_frequencies_hz
    nyquist = fs_hz / 2
    if not float(max(pair)) > nyquist:
        return None
    text = (
        "the horizontal resonances "
        + "/".join(f"{f:.1f}" for f in pair)
        + f" Hz lie above the Nyquist frequency {nyquist:g} Hz of {fs_hz:g} sps: the record "
        "cannot hold them and picking in it will be refused (a higher rate keeps them)"
    )
    warnings.warn(text, stacklevel=3)
    return text
