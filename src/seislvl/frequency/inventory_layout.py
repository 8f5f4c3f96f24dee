"""A sensor layout with the VBB orientations of a StationXML file
(:func:`seislvl.frequency.layout_from_inventory` on the file read)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from seislvl.errors import DataError
from seislvl.frequency.layout import SensorLayout, layout_from_inventory
from seislvl.io_safe import check_input_file

__all__ = ["layout_from_inventory_file"]


def layout_from_inventory_file(
    inventory_path: str | Path,
    *,
    channels: Sequence[str] = ("BHU", "BHV", "BHW"),
    names: Sequence[str] = ("VBB U", "VBB V", "VBB W"),
    x_azimuth_deg: float = 0.0,
    base: SensorLayout | None = None,
) -> SensorLayout:
    """Replace the VBB orientations of a layout by those of a StationXML file.

    Parameters
    ----------
    inventory_path : str or pathlib.Path
        The StationXML file (anything :func:`obspy.read_inventory` reads).
    channels : sequence of str, default ("BHU", "BHV", "BHW")
        Channel codes to use, in the order of ``names``.
    names : sequence of str, default ("VBB U", "VBB V", "VBB W")
        Sensors of ``base`` to replace.
    x_azimuth_deg : float, default 0.0
        Geographic azimuth of the LVL's +X axis [deg].
    base : SensorLayout or None, default None
        Layout to modify (:func:`seislvl.frequency.default_layout` if None).

    Returns
    -------
    SensorLayout
        ``base`` with the azimuths and dips of the channels
        (:func:`seislvl.frequency.layout_from_inventory`).

    Raises
    ------
    DataError
        Field ``inventory_path``, if the file cannot be read as an inventory.
    ConfigError
        If a channel is missing or has no orientation.

    References
    ----------
    .. [1] Fayon, L. et al. (2018), Space Sci. Rev. 214:119 (Sect. 5.2, Eq. 22).

    Examples
    --------
    >>> from seislvl.frequency import layout_from_inventory_file
    >>> layout_from_inventory_file("no-such-file.xml")
    Traceback (most recent call last):
    ...
    seislvl.errors.DataError: inventory_path: invalid value 'no-such-file.xml'; allowed: ...
    """
    import obspy

    check_input_file(inventory_path, "inventory_path")  # a FIFO would block ObsPy
    try:
        inventory = obspy.read_inventory(str(inventory_path))
    except Exception as exc:  # ObsPy raises many types for unreadable files
        reason = " ".join(str(exc).split())[:200]  # one line
        raise DataError(
            "inventory_path", str(inventory_path), f"a StationXML file ({reason})"
        ) from None
    return layout_from_inventory(
        inventory, channels=channels, names=names, x_azimuth_deg=x_azimuth_deg, base=base
    )
