"""From record sources (files or SDS channels, an optional StationXML) to the resonances: the
whole path of ``seislvl resonance`` (Sects. 3.3-3.4), choosing how the records are read."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from seislvl.canvas import Plot, returns_plot
from seislvl.defaults import PICK_BAND_HZ
from seislvl.errors import DataError
from seislvl.io_safe import check_input_file
from seislvl.model import LVLConfig
from seislvl.records.analysis import ResonanceAnalysis, analyse_records
from seislvl.records.analysis_files import analyse_psd_file, analyse_record_files, longer_than
from seislvl.records.prepare import prepare_record
from seislvl.records.reading import read_record

__all__ = ["SourceAnalysis", "analyse_sources", "read_inventory"]


def read_inventory(path: str | Path) -> Any:
    """A StationXML file as an :class:`obspy.Inventory`.

    Parameters
    ----------
    path
        The file.

    Returns
    -------
    obspy.Inventory

    Raises
    ------
    DataError
        For a file ObsPy cannot read as an inventory (field ``inventory``).
    """
    import obspy

    check_input_file(path, "inventory")  # a FIFO would block ObsPy
    try:
        return obspy.read_inventory(str(path))
    except Exception as exc:  # ObsPy raises many types for unreadable files
        reason = " ".join(str(exc).split())[:200]
        raise DataError("inventory", str(path), f"a StationXML file ({reason})") from None


@dataclass(frozen=True)
class SourceAnalysis:
    """The resonances of a test (and reference) source, with what was done to the records.

    Attributes
    ----------
    analysis
        The band check, picks, transfer function or PSDs, and track.
    steps
        What was done to the test record before picking, in words (rotation to Z/N/E, the
        response removed).
    units
        Units of the test record's samples.
    """

    analysis: ResonanceAnalysis
    steps: tuple[str, ...] = ()
    units: str = "counts"

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: ``steps`` and ``units``, then :meth:`ResonanceAnalysis.to_dict`."""
        return {"steps": list(self.steps), "units": self.units, **self.analysis.to_dict()}

    def format_text(self) -> str:
        """The ``done:`` lines of the steps, then the analysis (only the band check's finding
        when nothing was picked)."""
        lines = [f"done: {step}" for step in self.steps]
        if self.analysis.picks is not None:
            lines += self.analysis.format_text().splitlines()
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None) -> Plot:
        """:meth:`ResonanceAnalysis.plot`."""
        return self.analysis.plot(ax)


def analyse_sources(
    config: LVLConfig,
    test: str | Path,
    reference: str | Path | None = None,
    *,
    sds_root: str | Path | None = None,
    start: str | None = None,
    end: str | None = None,
    inventory: str | Path | None = None,
    remove_response: bool = False,
    band_hz: tuple[float, float] = PICK_BAND_HZ,
    segment_s: float = 20.0,
    window_s: float = 3600.0,
    force: bool = False,
    model: str = "the model",
    progress: bool | None = None,
    dask: str | Any | None = None,
) -> SourceAnalysis:
    """Read a test (and reference) record and find the LVL's resonances (Sects. 3.3-3.4).

    A test file (and a reference file) longer than ``window_s`` (without an archive,
    inventory or Dask) are read window by window from disk
    (:func:`~seislvl.records.analyse_record_files`, and without a reference
    :func:`~seislvl.records.analyse_psd_file`: bounded memory); otherwise both are
    read (:func:`~seislvl.records.read_record`), made ready with the inventory
    (:func:`~seislvl.records.prepare_record`) and analysed in memory
    (:func:`~seislvl.records.analyse_records`).

    Parameters
    ----------
    config : LVLConfig
        The configuration whose predicted resonances the band is checked against.
    test : str or Path
        The test sensor's record file, or with ``sds_root`` its channels
        ``NET.STA.LOC.CHA``.
    reference : str or Path, optional
        The reference sensor's, the same way; without it the picks come from the test
        sensor's PSDs.
    sds_root : str or Path, optional
        Root of an SDS archive (:func:`~seislvl.records.read_record`).
    start : str, optional
        With ``sds_root``: start time (anything :class:`obspy.UTCDateTime` reads).
    end : str, optional
        With ``sds_root``: end time.
    inventory : str or Path, optional
        StationXML of raw U/V/W channels (:func:`~seislvl.records.prepare_record`).
    remove_response : bool, default False
        With ``inventory``: remove the whole response instead of the sensitivity.
    band_hz : tuple of float, default (20.0, 60.0)
        Picking band [Hz].
    segment_s : float, default 20.0
        Welch segment [s].
    window_s : float, default 3600.0
        Tracking window [s]; 0 for none.
    force : bool, default False
        Pick although the band check finds that the resonances cannot be in the record.
    model : str, default "the model"
        How to name the configuration in the band check's statement.
    progress : bool or None, optional
        Progress bar of the tracking (:func:`~seislvl.records.track_resonances`).
    dask : str or distributed.Client or None, optional
        Dask scheduler of the tracking (``"local"`` or an address).

    Returns
    -------
    SourceAnalysis
        The analysis with the steps applied to the records and their units.

    Raises
    ------
    ConfigError
        For bad settings (as the functions named above).
    DataError
        For records or an inventory that cannot be read or used.

    References
    ----------
    .. [1] Fayon, L. et al. (2018). A numerical model of the SEIS leveling system transfer
       matrix and resonances. Space Sci. Rev. 214:119.

    Examples
    --------
    >>> import tempfile
    >>> from seislvl import preset_config
    >>> from seislvl.records import analyse_sources, write_lab_record
    >>> config = preset_config("fig13")
    >>> test, ref = write_lab_record(config, tempfile.mkdtemp(), hours=0.1, seed=1)
    >>> result = analyse_sources(config, test, ref, window_s=0)
    >>> result.analysis.picks.method, result.steps
    ('transfer', ())
    """
    inv = None if inventory is None else read_inventory(inventory)
    windowed = (
        sds_root is None
        and inv is None
        and bool(window_s)
        and dask is None
        and longer_than(str(test), window_s)
    )
    common = {"band_hz": band_hz, "segment_s": segment_s, "window_s": window_s}
    if windowed and reference is not None:  # a long record: read window by window from disk
        analysis = analyse_record_files(
            config, str(test), str(reference), force=force, model=model, **common
        )
        return SourceAnalysis(analysis)
    if windowed:  # the same without a reference: the test sensor's PSDs
        analysis = analyse_psd_file(config, str(test), force=force, model=model, **common)
        return SourceAnalysis(analysis)

    def prepared(source: str | Path) -> Any:
        st = read_record(source, sds_root=sds_root, start=start, end=end)
        return prepare_record(st, inv, remove_response=remove_response)

    t = prepared(test)
    r = None if reference is None else prepared(reference)
    analysis = analyse_records(
        config, t.stream, None if r is None else r.stream, force=force, model=model,
        progress=progress, dask=dask, units=t.units, **common,
    )  # fmt: skip
    return SourceAnalysis(analysis, t.steps, t.units)
