"""Raw records made ready for picking: U/V/W channels rotated to Z/N/E with the inventory,
optionally with the instrument response removed (ObsPy), saying what was done and the
units of the result."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from seislvl.canvas import Plot, returns_plot
from seislvl.errors import ConfigError, DataError, SeislvlError
from seislvl.records.psd import RecordPSD, record_psd
from seislvl.records.streams import channel_component

__all__ = ["PreparedRecord", "prepare_record"]


@dataclass(frozen=True)
class PreparedRecord:
    """A record made ready for picking (:func:`prepare_record`).

    Attributes
    ----------
    stream
        The Stream (Z/N/E after rotation).
    units
        Units of the samples: ``"counts"`` or ``"m/s"``.
    steps
        What was done, in words, in order.
    """

    stream: Any
    units: str
    steps: tuple[str, ...]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view (the command line's ``steps`` and ``units``)."""
        return {"steps": list(self.steps), "units": self.units}

    def format_text(self) -> str:
        """One ``done:`` line per step (nothing when the record was used as it is)."""
        return "\n".join(f"done: {step}" for step in self.steps)

    def __str__(self) -> str:
        return self.format_text()

    def psd(self, *, segment_s: float = 20.0) -> RecordPSD:
        """The record's PSDs in its units (:func:`seislvl.records.record_psd`)."""
        return record_psd(self.stream, segment_s=segment_s, units=self.units)

    @returns_plot
    def plot(self, ax: Any = None) -> Plot:
        """The three components against time, in the record's units
        (:func:`seislvl.plotting.plot_record`; the PSDs: ``psd().plot()``); returns the
        Plot."""
        from seislvl.plotting import plot_record

        return plot_record(self.stream, units=self.units, ax=ax)


def _has_uvw(st: Any) -> bool:
    return {"U", "V", "W"} <= {channel_component(tr) for tr in st}


def prepare_record(
    stream: Any,
    inventory: Any | None = None,
    *,
    remove_response: bool = False,
    pre_filt_fraction: float = 0.8,
) -> PreparedRecord:
    """Rotate raw U/V/W channels to Z/N/E with the inventory, optionally removing the
    instrument response (ObsPy).

    The VBB U/V/W sensitivities differ (up to 5 % on InSight), so counts are not rotated as
    they are: each channel is first divided by its overall sensitivity
    (``Stream.remove_sensitivity``, flat band), or, with ``remove_response``, corrected for
    its whole response (``Stream.remove_response(output="VEL")`` with a cosine pre-filter
    from 0.005 to ``pre_filt_fraction`` of the Nyquist frequency).  Then
    ``Stream.rotate("->ZNE", inventory=..., components=("UVW",))`` uses the channels'
    azimuths and dips.  Streams already in Z/N/E (or 1/2/Z) only get the response step.

    Parameters
    ----------
    stream : obspy.Stream
        Raw (counts) or Z/N/E record.
    inventory : obspy.Inventory, optional
        Orientations and responses of the channels; needed for U/V/W channels.
    remove_response : bool, default False
        Remove the whole instrument response (to m/s) rather than the flat sensitivity.
    pre_filt_fraction : float, default 0.8
        Upper end of the cosine pre-filter, as a fraction of the Nyquist frequency.

    Returns
    -------
    PreparedRecord

    Raises
    ------
    ConfigError
        If U/V/W channels come without an inventory, or for bad options.
    DataError
        If ObsPy cannot apply the inventory to the record (channel not in the inventory, no
        response or orientation).
    """
    steps: list[str] = []
    units = "counts"
    uvw = _has_uvw(stream)
    if inventory is None:
        if uvw:
            raise ConfigError(
                "--inventory",
                None,
                "a StationXML file with the U/V/W azimuths, dips and responses, to rotate "
                "the raw U/V/W channels to Z/N/E",
            )
        if remove_response:
            raise ConfigError("--remove-response", True, "used with --inventory")
        return PreparedRecord(stream, units, ())  # nothing to do: no copy of a long record
    st = stream.copy()
    if not 0 < pre_filt_fraction < 1:
        raise ConfigError("pre_filt_fraction", pre_filt_fraction, "0 < fraction < 1")
    try:
        if remove_response:
            nyq = 0.5 * min(tr.stats.sampling_rate for tr in st)
            pre = (0.0025 * nyq, 0.005 * nyq, pre_filt_fraction * nyq, 0.95 * nyq)
            st.detrend("demean")
            st.remove_response(inventory=inventory, output="VEL", pre_filt=pre)
            steps.append(
                "instrument response removed with the inventory (ObsPy remove_response, "
                f"output velocity, pre-filter {pre[1]:.3g}-{pre[2]:.3g} Hz)"
            )
        else:
            sens = {}
            for tr in st:
                sens[tr.stats.channel] = inventory.get_response(
                    tr.id, tr.stats.starttime
                ).instrument_sensitivity.value
            st.remove_sensitivity(inventory)
            spread = (max(sens.values()) / min(sens.values()) - 1) * 100
            steps.append(
                "each channel divided by its sensitivity from the inventory (flat band; the "
                f"sensitivities differ by up to {spread:.1f} %)"
            )
        units = "m/s"
        if uvw:
            st.rotate("->ZNE", inventory=inventory, components=("UVW",))
            steps.append(
                "U/V/W rotated to Z/N/E with the inventory's azimuths and dips (ObsPy "
                'Stream.rotate("->ZNE"))'
            )
    except SeislvlError:
        raise
    except Exception as exc:  # ObsPy raises many types for a mismatched inventory
        raise DataError(
            "--inventory",
            " ".join(str(exc).split())[:200],
            "an inventory with the record's channels, their responses and orientations",
        ) from None
    return PreparedRecord(st, units, tuple(steps))
