"""Phase velocities of a record on disk (Sect. 5.2, Eq. 20): an HP3 directory
(:func:`seislvl.rotation.write_hp3`, ground motion at the feet) or a MiniSEED file with the six
SEIS channels, read with the layout, the source azimuth and the feet each needs; and the
rotation rates of the platform or of the ground as ``?J?`` traces.

The source azimuth of a six-channel record (for the transverse axis ``z x p``) is the one given,
else the source of the ``hp3.json`` that ``seislvl hp3`` wrote beside the record
(:func:`seislvl.rotation.record_geometry`), else :data:`seislvl.defaults.FIG24_AZIMUTH_DEG`
(HP3 in the Fig. 24 geometry).  With an ``hp3.json``, the configuration's feet must be the
record's (:func:`seislvl.rotation.check_feet`): the LVL response is removed there.

Every velocity is marked reliable only when it passes the physical plausibility checks of
:mod:`seislvl.rotation.plausibility` (no stuck or clipped channel, the channels' RMS within a
ratio of 1e5, the six outputs moving as one rigid platform, c within 20 m/s-10 km/s); a
failing check names itself, its value and its limit in ``problem``.
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from seislvl.canvas import Plot, returns_plot
from seislvl.defaults import FIG24_AZIMUTH_DEG, PHASE_BAND_HZ
from seislvl.errors import ConfigError, DataError
from seislvl.frequency import (
    InversionQuality,
    SensorLayout,
    default_layout,
    inversion_quality,
    layout_from_inventory_file,
)
from seislvl.io_safe import atomic_path
from seislvl.model import LVLConfig
from seislvl.records import read_record
from seislvl.rotation.beside import record_geometry
from seislvl.rotation.curvature import curvature_bias
from seislvl.rotation.hp3 import check_feet, read_hp3
from seislvl.rotation.phase_velocity_paths import (
    PhaseVelocities,
    phase_velocities_from_hp3,
    phase_velocities_from_six_channels,
)
from seislvl.rotation.plausibility import Plausibility, check_outputs, check_phase_velocities
from seislvl.rotation.six_sensors import LVLMotion, channel_names, rotation_stream

__all__ = ["ROTATION_FRAMES", "RecordPhaseVelocities", "phase_velocities_from_records"]

#: The frames of the rotation rates written: the platform's (Eq. 22 inverted) and the ground's
#: (the LVL's mechanical response of the configuration removed).
ROTATION_FRAMES = ("platform", "ground")
#: Where the source azimuth came from without one given or an ``hp3.json``.
_DEFAULT_AZIMUTH_FROM = "default (Fig. 24)"


@dataclass(frozen=True)
class RecordPhaseVelocities:
    """Eq. 20 fitted along each path of a record on disk (a :class:`seislvl.model.Result`).

    Attributes
    ----------
    path
        The record read: an HP3 directory or a six-channel MiniSEED file.
    six_channels
        Whether it is a six-channel record (else an HP3 directory).
    phase_velocities
        The fits (:class:`seislvl.rotation.PhaseVelocities`), marked not reliable where a
        plausibility check fails (:func:`seislvl.rotation.plausibility.check_phase_velocities`).
    inversion
        The six-sensor inversion of the layout used (:func:`seislvl.frequency.inversion_quality`).
    sensor_orientation
        How the layout was made, in words.
    source_azimuth_from
        Where the source azimuth came from (six channels; ``None`` for HP3 directories).
    network, station
        SEED codes of the record, given to the rotation traces.
    rotation_path
        The rotation rates written, as given, or ``None``.
    frame_written
        Their frame (:data:`ROTATION_FRAMES`), or ``None``.
    plausibility
        The checks on the six outputs that were inverted
        (:func:`seislvl.rotation.plausibility.check_outputs`), or ``None``.
    """

    path: Path
    six_channels: bool
    phase_velocities: PhaseVelocities
    inversion: InversionQuality
    sensor_orientation: str
    source_azimuth_from: str | None = None
    network: str = "XX"
    station: str = "LVL"
    rotation_path: str | os.PathLike[str] | None = None
    frame_written: str | None = None
    plausibility: Plausibility | None = None

    @property
    def band_hz(self) -> tuple[float, float]:
        """The band-pass of the fits [Hz]."""
        return self.phase_velocities.band_hz

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: ``band_hz``, ``sensor_orientation``, the source azimuth and where it came
        from (six channels), the fits (:meth:`seislvl.rotation.PhaseVelocities.to_dict`),
        ``plausibility`` (:meth:`seislvl.rotation.plausibility.Plausibility.to_dict`),
        ``frame_written`` (six channels), ``inversion``, and ``wrote`` when written."""
        pv = self.phase_velocities
        out: dict[str, Any] = {"band_hz": list(pv.band_hz)}
        out["sensor_orientation"] = self.sensor_orientation
        if self.six_channels:
            out["source_azimuth_deg"] = pv.source_azimuth_deg
            out["source_azimuth_from"] = self.source_azimuth_from
        out.update(pv.to_dict())
        if self.plausibility is not None:
            out["plausibility"] = self.plausibility.to_dict()
        if self.six_channels or self.rotation_path is not None:
            out["frame_written"] = self.frame_written
        out["inversion"] = self.inversion.to_dict()
        if self.rotation_path is not None:
            out["wrote"] = str(self.rotation_path)
        return out

    def format_text(self) -> str:
        """The layout (and the rate of six channels), the fits, the plausibility checks, then
        the inversion's quality."""
        head = f"sensor orientations: {self.sensor_orientation}"
        if self.six_channels:
            head += f"; six channels at {self.phase_velocities.motion.fs_hz:g} sps"
        lines = [head, self.phase_velocities.format_text()]
        if self.plausibility is not None:
            lines.append(self.plausibility.format_text())
        return "\n".join([*lines, self.inversion.format_text()])

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None) -> Plot:
        """The fit from the feet (Fig. 23, lower), or the six sensors' without feet
        (:meth:`seislvl.rotation.PhaseVelocities.plot`); returns the Plot."""
        return self.phase_velocities.plot(ax=ax)

    def rotation_stream(self, *, frame: str = "ground") -> Any:
        """Give the rotation rates of ``frame`` as ``?J1``, ``?J2``, ``?JZ`` traces [rad/s].

        About X, Y and Z (:func:`seislvl.rotation.rotation_stream`), with the record's network
        and station codes.

        Parameters
        ----------
        frame : {"platform", "ground"}, default "ground"
            The platform's rotation (Eq. 22 inverted) or the ground's (the LVL response of the
            configuration removed).

        Returns
        -------
        obspy.Stream
            Three traces [rad/s].

        Raises
        ------
        ConfigError
            For a frame not in :data:`ROTATION_FRAMES`.
        """
        if frame not in ROTATION_FRAMES:
            raise ConfigError("frame", frame, " or ".join(map(repr, ROTATION_FRAMES)))
        motion = self.phase_velocities.motion
        if frame == "ground":
            g = self.phase_velocities.ground_motion
            motion = LVLMotion(motion.fs_hz, g.acceleration, g.rotation_rate, motion.outputs)
        return rotation_stream(motion, network=self.network, station=self.station)

    def write_rotation(
        self, rotation_path: str | os.PathLike[str], *, frame: str = "ground"
    ) -> RecordPhaseVelocities:
        """Write :meth:`rotation_stream` as MiniSEED (float64), atomically.

        The file is complete or left as it was.

        Parameters
        ----------
        rotation_path : str or os.PathLike
            The MiniSEED file.
        frame : {"platform", "ground"}, default "ground"
            As for :meth:`rotation_stream`.

        Returns
        -------
        RecordPhaseVelocities
            This result with ``rotation_path`` and ``frame_written`` set.

        Raises
        ------
        ConfigError
            For a frame not in :data:`ROTATION_FRAMES`.
        DataError
            Field ``rotation_path``, for a file that cannot be written.
        """
        stream = self.rotation_stream(frame=frame)
        with atomic_path(rotation_path, "rotation_path") as tmp:
            stream.write(str(tmp), format="MSEED", encoding="FLOAT64")
        return replace(self, rotation_path=rotation_path, frame_written=frame)


def phase_velocities_from_records(
    config: LVLConfig,
    path: str | Path,
    *,
    layout: SensorLayout | None = None,
    layout_name: str | None = None,
    band_hz: tuple[float, float] = PHASE_BAND_HZ,
    source_azimuth_deg: float | None = None,
    source_azimuth_from: str = "source_azimuth_deg",
    geometric_correction: bool = True,
    inventory_path: str | Path | None = None,
    x_azimuth_deg: float | None = None,
    rotation_path: str | os.PathLike[str] | None = None,
    frame: str = "ground",
) -> RecordPhaseVelocities:
    """Fit Eq. 20 along each path of a record on disk (an HP3 directory or six channels).

    An HP3 directory gives the velocity from the feet, from the modelled six sensors and in
    the ground frame; a six-channel MiniSEED file from the six sensors (Eq. 22 inverted) and
    in the ground frame.

    A velocity is marked reliable only when it passes the physical plausibility checks
    (:mod:`seislvl.rotation.plausibility`; a failing one is named in ``problem`` with its
    value and limit, nothing is raised):

    * no channel stuck (one run of equal samples over 5 % of the record) or clipped
      (1 % of its samples at its largest or smallest value);
    * the six channels' RMS in the band within a ratio of
      :data:`~seislvl.rotation.plausibility.MAX_RMS_RATIO` (1e5; mixed units differ by 1e3,
      1e6 or 1e9);
    * the rigid-body residual, the share of the band-passed outputs that no rigid
      translation of the platform explains, at most
      :data:`~seislvl.rotation.plausibility.MAX_RIGID_RESIDUAL` (0.3; a channel's flipped
      sign gives 0.3-0.9, a rigid platform about ``omega * 7 cm / c``);
    * c within :data:`~seislvl.rotation.plausibility.PLAUSIBLE_C_M_S` (20 m/s to 10 km/s:
      regolith to rock), for the feet's fit too.

    The first three apply to the six-sensor and ground-frame velocities (both Eq. 22
    inverted); units common to the six channels change none of them.

    Parameters
    ----------
    config : LVLConfig
        The LVL the sensors sit on, whose response is removed for the ground frame.
    path : str or pathlib.Path
        An HP3 directory (:func:`seislvl.rotation.write_hp3`) or a MiniSEED file with the six
        channels (VBB U/V/W at location 0x, SP1-SP3 as ?HU/?HV/?HW at 6x, in m/s^2).
    layout : SensorLayout or None, default None
        The six sensors (:func:`seislvl.frequency.default_layout` if None).
    layout_name : str or None, default None
        How the layout is named in ``sensor_orientation`` (default ``"default layout"`` or
        ``"given layout"``).
    band_hz : (float, float), default :data:`seislvl.defaults.PHASE_BAND_HZ`
        Band-pass of the fits [Hz].
    source_azimuth_deg : float or None, default None
        Six channels: azimuth of the source from +X [deg]; None: the ``hp3.json`` beside the
        record, else :data:`seislvl.defaults.FIG24_AZIMUTH_DEG`.
    source_azimuth_from : str, default "source_azimuth_deg"
        How a given ``source_azimuth_deg`` is named in ``source_azimuth_from``.
    geometric_correction : bool, default True
        HP3 directories: correct the feet's vertical motion for the 1/sqrt(r) spreading
        (Eq. 21).
    inventory_path : str, pathlib.Path or None, default None
        A StationXML file whose VBB U/V/W azimuths and dips replace the layout's
        (:func:`seislvl.frequency.layout_from_inventory_file`).
    x_azimuth_deg : float or None, default None
        With ``inventory_path``: geographic azimuth of the LVL +X axis [deg] (None: 0).
    rotation_path : str, os.PathLike or None, default None
        Write the rotation rates of ``frame`` there (:meth:`RecordPhaseVelocities.write_rotation`).
    frame : {"platform", "ground"}, default "ground"
        The frame of the rotation rates written.

    Returns
    -------
    RecordPhaseVelocities
        The fits, the plausibility checks, the layout's inversion quality and what was read
        and written.

    Raises
    ------
    ConfigError
        For a band outside (0, Nyquist) or without energy, a non-finite angle, a frame not in
        :data:`ROTATION_FRAMES`, options the record does not use (a source azimuth for an HP3
        directory, no geometric correction for six channels, ``x_azimuth_deg`` without an
        inventory), a layout without the inventory's channels, or a configuration whose feet
        are not those of the ``hp3.json`` beside the record.
    DataError
        Field ``path`` for a file ObsPy cannot read; for an HP3 directory, a ``hp3.json`` or
        six channels that cannot be used; field ``inventory_path`` for an unreadable
        inventory; field ``rotation_path`` for a file that cannot be written.

    References
    ----------
    .. [1] Fayon, L. et al. (2018), Space Sci. Rev. 214:119 (Sect. 5.2, Eqs. 20-22).

    Examples
    --------
    >>> import tempfile
    >>> from seislvl import preset_config
    >>> from seislvl.rotation import hp3_wavefield, phase_velocities_from_records, write_hp3
    >>> config = preset_config("fig13")
    >>> folder = tempfile.mkdtemp()
    >>> _ = write_hp3(hp3_wavefield(seed=1), folder)
    >>> result = phase_velocities_from_records(config, folder, band_hz=(10.0, 20.0))
    >>> 140 < result.phase_velocities.feet.c_m_s < 160
    True
    """
    if frame not in ROTATION_FRAMES:
        raise ConfigError("frame", frame, " or ".join(map(repr, ROTATION_FRAMES)))
    six_channels = Path(path).is_file()
    _check_options(six_channels, source_azimuth_deg, geometric_correction)
    layout, orientation = _layout(layout, layout_name, inventory_path, x_azimuth_deg)
    band = (float(band_hz[0]), float(band_hz[1]))
    if six_channels:
        pv, azimuth_from, codes, names = _from_six_channels(
            config, Path(path), layout, band, source_azimuth_deg, source_azimuth_from
        )
    else:
        rec = read_hp3(str(path))
        pv = phase_velocities_from_hp3(
            config, rec, layout=layout, band_hz=band, geometric_correction=geometric_correction
        )
        azimuth_from, codes, names = None, ("XX", "LVL"), None
    checks = check_outputs(
        pv.motion.outputs, pv.motion.fs_hz, pv.band_hz, layout=layout, names=names
    )
    result = RecordPhaseVelocities(
        Path(path), six_channels, check_phase_velocities(pv, checks), inversion_quality(layout),
        orientation, azimuth_from, *codes, plausibility=checks,
    )  # fmt: skip
    if rotation_path is not None:
        result = result.write_rotation(rotation_path, frame=frame)
    return result


def _check_options(
    six_channels: bool, source_azimuth_deg: float | None, geometric_correction: bool
) -> None:
    """Refuse what this kind of record would not use."""
    if six_channels and not geometric_correction:
        raise ConfigError(
            "geometric_correction", False, "True for a six-channel record (it corrects the feet)"
        )
    if not six_channels and source_azimuth_deg is not None:
        raise ConfigError(
            "source_azimuth_deg", source_azimuth_deg, "None for an HP3 directory (it has one)"
        )


def _layout(
    layout: SensorLayout | None,
    layout_name: str | None,
    inventory_path: str | Path | None,
    x_azimuth_deg: float | None,
) -> tuple[SensorLayout, str]:
    """The layout (with the inventory's VBB orientations) and how it was made, in words."""
    name = layout_name or ("default layout" if layout is None else "given layout")
    layout = default_layout() if layout is None else layout
    if inventory_path is None:
        if x_azimuth_deg is not None:
            raise ConfigError("x_azimuth_deg", x_azimuth_deg, "only with inventory_path")
        return layout, name
    x_azimuth = 0.0 if x_azimuth_deg is None else float(x_azimuth_deg)
    layout = layout_from_inventory_file(inventory_path, x_azimuth_deg=x_azimuth, base=layout)
    return layout, (
        f"{name}, VBB U/V/W azimuths and dips from {Path(inventory_path).name} (LVL +X at "
        f"azimuth {x_azimuth:g} deg)"
    )


def _from_six_channels(
    config: LVLConfig,
    path: Path,
    layout: SensorLayout,
    band: tuple[float, float],
    source_azimuth_deg: float | None,
    source_azimuth_from: str,
) -> tuple[PhaseVelocities, str, tuple[str, str], tuple[str, ...]]:
    """The fits of six channels, where their source azimuth came from, the record's network
    and station codes, and the channels' names (sensor and SEED id)."""
    try:
        stream = read_record(path)
    except DataError as exc:  # the record named by its parameter
        raise DataError("path", exc.value, exc.allowed) from None
    beside = record_geometry(path)  # the hp3.json `seislvl hp3` wrote, if any
    if source_azimuth_deg is not None:
        azimuth, azimuth_from = float(source_azimuth_deg), source_azimuth_from
    elif beside is not None:
        azimuth, azimuth_from = beside.source_azimuth_deg, str(beside.path)
    else:
        azimuth, azimuth_from = FIG24_AZIMUTH_DEG, _DEFAULT_AZIMUTH_FROM
    if beside is not None:  # the LVL response is removed at the configuration's feet
        check_feet(config, beside.feet_xy_m, what=str(beside.path))
    pv = phase_velocities_from_six_channels(
        config, stream, layout=layout, band_hz=band, source_azimuth_deg=azimuth
    )
    if beside is not None and source_azimuth_deg is None and pv.ground.c_m_s > 0:
        # the source's distance is known: the wavefield-sampling bias, as for the folder
        bias = curvature_bias(beside.feet_xy_m, beside.source_xy_m, band, pv.ground.c_m_s)
        pv = dataclasses.replace(pv, curvature=bias)
    names = channel_names(stream, layout)
    return pv, azimuth_from, (stream[0].stats.network, stream[0].stats.station), names
