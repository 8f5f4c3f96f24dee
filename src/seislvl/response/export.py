"""The LVL stage of one channel, exported to StationXML and verified (Sects. 5.2, 7).

:func:`lvl_channel_export` builds the stage for a channel, with the channel's orientation
from the inventory: the poles and zeros of the model (:func:`~seislvl.response.lvl_poles_zeros`),
reduced to a minimal realisation for the band, first in a copy of the channel's inventory.
:func:`write_lvl_inventory` writes, reads back and checks it with ObsPy and SciPy against the
model (:func:`verify_lvl_response`); a failure says why (``response.rational``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from seislvl.canvas import Plot, returns_plot
from seislvl.errors import ConfigError, SolverError
from seislvl.frequency import SensorLayout, default_layout, with_channel_orientation
from seislvl.model import LVLConfig, eigenmodes
from seislvl.response.channel import (
    ChannelResponse,
    channel_lvl_response,
    read_channel_response,
    sensor_for_channel,
)
from seislvl.response.poles_zeros import (
    LVLPolesZeros,
    lvl_poles_zeros,
    minimal_poles_zeros,
    zpk_response,
)
from seislvl.response.rational import rational_limit
from seislvl.response.refit import refit_zeros, stage_errors
from seislvl.response.stage import append_lvl_stage, lvl_response_stage, sensitivity_note
from seislvl.response.verify import ResponseCheck, verify_lvl_response

if TYPE_CHECKING:
    pass

__all__ = [
    "LVLExport",
    "lvl_channel_export",
    "write_lvl_inventory",
]


@dataclass(frozen=True)
class LVLExport:
    """The LVL stage of one channel, ready to be written (:func:`lvl_channel_export`).

    Attributes
    ----------
    seed_id, sensor
        ``NET.STA.LOC.CHA``, and the sensor of ``layout`` the stage models.
    layout
        The layout used (with the channel's orientation from the inventory by default).
    orientation
        Where the sensor's axis came from, in words.
    config
        The LVL configuration.
    poles_zeros
        The minimal realisation written into the stage.
    full_size
        ``(n_poles, n_zeros)`` of the state-space realisation before reduction.
    stage
        The ObsPy ``PolesZerosResponseStage``.
    inventory
        Copy of the channel's inventory with the stage first in its response.
    original_response
        The channel's response without the LVL.
    band_hz
        Band the stage is checked over [Hz].
    epoch
        The channel epoch (ObsPy ``Channel``) that carries the stage; the file's other
        epochs of the channel are written unchanged.
    refit
        Whether the zeros were refitted to the hysteretic model (``fit`` of
        :func:`lvl_channel_export`): ``"not tried"``, ``"used"``, or ``"worse"`` (tried, and
        further from the model than the state space's, which was kept).
    """

    seed_id: str
    sensor: str
    layout: SensorLayout
    orientation: str
    config: LVLConfig
    poles_zeros: LVLPolesZeros
    full_size: tuple[int, int]
    stage: Any
    inventory: Any
    original_response: Any
    band_hz: tuple[float, float]
    refit: str = "not tried"
    epoch: Any = None

    @property
    def file_text(self) -> str:
        """What the written file holds beside the stage, in words: the channel's epoch that
        carries it, and the channels and epochs written unchanged."""
        chans = [c for n in self.inventory for s in n for c in s]
        same = [c for n in self.inventory for s in n for c in s
                if f"{n.code}.{s.code}.{c.location_code}.{c.code}" == self.seed_id]  # fmt: skip
        text = f"the file holds {len(chans)} channel epoch(s); only {self.seed_id}"
        if self.epoch is not None and len(same) > 1:
            end = self.epoch.end_date or "open"
            text += f" from {self.epoch.start_date} to {end} (1 of its {len(same)} epochs)"
        return text + " carries the LVL stage, the others are written unchanged"

    def to_dict(self) -> dict[str, Any]:
        """Summary for JSON output."""
        st = self.stage
        return {
            "seed_id": self.seed_id,
            "sensor": self.sensor,
            "orientation": self.orientation,
            "n_poles": len(st.poles),
            "n_zeros": len(st.zeros),
            "full_n_poles_zeros": list(self.full_size),
            "normalization_factor": st.normalization_factor,
            "normalization_frequency_hz": st.normalization_frequency,
            "stage_gain": st.stage_gain,
            "band_hz": list(self.band_hz),
            "fit": self.poles_zeros.fit,
            "refit": self.refit,
            "file": self.file_text,
            "max_singularity_rad_s": float(
                np.abs(np.concatenate([self.poles_zeros.poles, self.poles_zeros.zeros])).max()
            ),
        }

    def format_text(self) -> str:
        """The stage, where the sensor's axis came from and the overall sensitivity."""
        st = self.stage
        note = sensitivity_note(
            self.original_response, self.inventory, self.seed_id, epoch=self.epoch
        )
        return (
            f"{self.seed_id} with an LVL stage ({self.sensor}, {len(st.poles)} poles, "
            f"{len(st.zeros)} zeros, A0 {st.normalization_factor:.6g} at "
            f"{st.normalization_frequency:g} Hz, stage gain {st.stage_gain:.6g}; "
            f"{self.poles_zeros.q_text})\norientation: {self.orientation}\n{note}\n"
            f"{self.file_text}"
        )

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None, *, n_freq: int = 400) -> Plot:
        """Gain of the stage (``A0 * stage gain`` with its poles and zeros) and of the model
        (hysteretic Q) over the export's band, by
        :func:`seislvl.plotting.plot_transfer_gain`; returns the Plot."""
        from seislvl.frequency import TransferFunction
        from seislvl.plotting import plot_transfer_gain

        f = np.geomspace(*self.band_hz, n_freq)
        st = self.stage
        k = st.normalization_factor * st.stage_gain
        stage = zpk_response(st.zeros, st.poles, k, f)
        model = channel_lvl_response(self.config, f, sensor=self.sensor, layout=self.layout)
        names = ("LVL stage (poles and zeros)", "seislvl (hysteretic Q)")
        tf = TransferFunction(f, np.array([[stage], [model]]), names, ("ground",))
        return plot_transfer_gain(
            tf, [(n, "ground") for n in names], ax=ax, title=f"{self.seed_id} ({self.sensor})"
        )


def lvl_channel_export(
    config: LVLConfig,
    channel: ChannelResponse,
    *,
    sensor: str | None = None,
    layout: SensorLayout | None = None,
    use_orientation: bool = True,
    x_azimuth_deg: float = 0.0,
    band_hz: tuple[float, float] | None = None,
    fit: str = "auto",
    gain_tol: float = 0.02,
    phase_tol_deg: float = 2.0,
) -> LVLExport:
    """Build the LVL response stage of a channel (Sects. 5.2, 6), ready for StationXML.

    Parameters
    ----------
    config : LVLConfig
        LVL configuration (finite ground stiffnesses).
    channel : ChannelResponse
        From :func:`read_channel_response`.
    sensor : str, optional
        Sensor of the layout; default from the channel code (:func:`sensor_for_channel`).
    layout : SensorLayout, optional
        Base layout (default :func:`seislvl.frequency.default_layout`).
    use_orientation : bool, default True
        Take the sensor's axis from the channel's azimuth and dip (default).  A file without
        them (a RESP file) keeps the layout's axis, and ``orientation`` says so.
    x_azimuth_deg : float, default 0.0
        Geographic azimuth of the LVL's +X axis [deg].
    band_hz : tuple of float, optional
        Band of the stage [Hz]; default 0.01 Hz to 1.25 times the upper horizontal
        resonance (above it the viscous equivalent of Q drifts from the hysteretic model).
    fit : {"auto", "state space", "refit"}, default "auto"
        The stage's zeros and gain: those of the viscous stand-in's state space, or refitted
        to the hysteretic model with the poles kept (:func:`seislvl.response.refit.refit_zeros`).
        ``"auto"`` keeps the state space's where it is within ``gain_tol`` and
        ``phase_tol_deg`` of the model over the band, and otherwise the closer of the two
        (the refit where platform modes overlap: fig14, Table 1 case 5; the state space for
        a very low Q, where neither holds the frequency-independent loss).
    gain_tol, phase_tol_deg : float
        The limits ``"auto"`` judges by (those :func:`write_lvl_inventory` verifies with).

    Returns
    -------
    LVLExport
        The stage (poles and zeros [rad/s], normalisation, gain), first in a copy of the
        channel's inventory, with the minimal realisation it holds and the band.

    Raises
    ------
    ConfigError
        If the sensor cannot be told from the channel code or is not in the layout, for an
        infinite ground stiffness, or for invalid values.
    SolverError
        If the minimal realisation leaves singularities that are not in conjugate pairs.

    Notes
    -----
    One sensor's LVL transfer function (Eqs. 14, 22, 31) as poles and zeros, the hysteretic
    ``(1 + i/Q)`` as its viscous equivalent at the horizontal resonances; the stage comes
    first, so removing the response removes the LVL resonances too (Sects. 3.4, 6).

    References
    ----------
    .. [1] Fayon, L. et al. (2018). A numerical model of the SEIS leveling system transfer
       matrix and resonances. Space Sci. Rev. 214:119.

    Examples
    --------
    >>> import obspy
    >>> from seislvl import preset_config
    >>> from seislvl.response import ChannelResponse, lvl_channel_export
    >>> inv = obspy.read_inventory().select(station="FUR", channel="HHN")  # ObsPy's example
    >>> channel = ChannelResponse("GR.FUR..HHN", inv[0][0][0], inv)
    >>> export = lvl_channel_export(preset_config("fig13"), channel, sensor="SP2")
    >>> export.sensor, len(export.stage.poles) > 0
    ('SP2', True)
    """
    code = channel.seed_id.split(".")[-1]
    if sensor is None:
        sensor = sensor_for_channel(code)
        if sensor is None:
            raise ConfigError(
                "sensor",
                None,
                f"a sensor name for {channel.seed_id} (only VBB U/V/W codes are recognised; "
                "give e.g. SP1, the vertical SP)",
            )
    lay = default_layout() if layout is None else layout
    lay.sensor(sensor)  # unknown names raise here
    ch = channel.channel
    if not use_orientation:
        orientation = "the layout's axis (inventory orientation not used)"
    elif ch.azimuth is None or ch.dip is None:
        orientation = "the layout's axis (the file gives no azimuth/dip)"
    else:
        lay = with_channel_orientation(
            lay, sensor, float(ch.azimuth), float(ch.dip), x_azimuth_deg=x_azimuth_deg
        )
        orientation = (
            f"inventory azimuth {float(ch.azimuth):g} deg, dip {float(ch.dip):g} deg "
            f"(LVL +X at azimuth {x_azimuth_deg:g} deg)"
        )
    f_h = eigenmodes(config).horizontal_frequencies_hz
    if band_hz is None:
        band_hz = (0.01, 1.25 * float(f_h[1]))
    band_hz = (float(band_hz[0]), float(band_hz[1]))
    full = lvl_poles_zeros(config, sensor=sensor, layout=lay)
    pz = minimal_poles_zeros(full, band_hz=band_hz)
    if fit not in ("auto", "state space", "refit"):
        raise ConfigError("fit", fit, "'auto', 'state space' or 'refit'")
    for name, tol in (("gain_tol", gain_tol), ("phase_tol_deg", phase_tol_deg)):
        if not (isinstance(tol, int | float) and math.isfinite(tol) and tol > 0):
            raise ConfigError(name, tol, "> 0, finite")
    where = {"sensor": sensor, "layout": lay, "band_hz": band_hz}

    def excess(x: LVLPolesZeros) -> float:  # the larger error, in units of its limit
        gain_err, phase_err = stage_errors(x, config, **where)
        return max(gain_err / gain_tol, phase_err / phase_tol_deg)

    if fit != "state space" and (fit == "refit" or excess(pz) > 1):
        refit = minimal_poles_zeros(refit_zeros(pz, config, **where), band_hz=band_hz, cancel_tol=0)
        used = fit == "refit" or excess(refit) < excess(pz)
        pz, refit_state = (refit, "used") if used else (pz, "worse")
    else:
        refit_state = "not tried"
    sens = channel.response.instrument_sensitivity
    f_norm = float(sens.frequency) if sens is not None and sens.frequency else 1.0
    if not (band_hz[0] <= f_norm <= 0.1 * float(f_h[0])):
        f_norm = 0.1 * float(f_h[0])  # flat band: a decade below the lower resonance
    stage = lvl_response_stage(pz, normalization_frequency_hz=f_norm)
    inv = append_lvl_stage(channel.inventory, channel.seed_id, stage, epoch=channel.channel)
    return LVLExport(
        channel.seed_id,
        sensor,
        lay,
        orientation,
        config,
        pz,
        (len(full.poles), len(full.zeros)),
        stage,
        inv,
        channel.response,
        band_hz,
        refit_state,
        channel.channel,
    )


def write_lvl_inventory(
    export: LVLExport,
    path: str | Path,
    *,
    gain_tol: float = 0.02,
    phase_tol_deg: float = 2.0,
) -> ResponseCheck:
    """Write the inventory with the LVL stage as StationXML, only if it reads back right.

    The file is written next to ``path`` under a temporary name, read back with ObsPy and
    evaluated (:func:`verify_lvl_response`); it replaces ``path`` only when every
    evaluation is within ``gain_tol`` and ``phase_tol_deg`` over the export's band.

    Parameters
    ----------
    export : LVLExport
        From :func:`lvl_channel_export`.
    path : str or pathlib.Path
        The StationXML file to write.
    gain_tol, phase_tol_deg : float
        Largest relative gain error (default 0.02) and phase error [deg] (default 2) accepted.

    Returns
    -------
    ResponseCheck
        The verification.

    Raises
    ------
    SolverError
        With the numbers, if the file read back differs from the model (nothing is
        written).
    DataError
        If ``path`` cannot be written (nothing is written).

    References
    ----------
    .. [1] Fayon, L. et al. (2018), Space Sci. Rev. 214:119 (Sects. 5.2, 6).

    Examples
    --------
    >>> import pathlib, tempfile, obspy
    >>> from seislvl import preset_config
    >>> from seislvl.response import ChannelResponse, lvl_channel_export, write_lvl_inventory
    >>> inv = obspy.read_inventory().select(station="FUR", channel="HHN")  # ObsPy's example
    >>> channel = ChannelResponse("GR.FUR..HHN", inv[0][0][0], inv)
    >>> export = lvl_channel_export(preset_config("fig13"), channel, sensor="SP2")
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "GR.FUR.xml"
    >>> write_lvl_inventory(export, path).ok, path.exists()
    (True, True)
    """
    from seislvl.io_safe import atomic_path

    with atomic_path(Path(path), "output") as tmp:  # renamed into place only if it reads back
        export.inventory.write(str(tmp), format="STATIONXML")
        when = None if export.epoch is None else export.epoch.start_date  # the same epoch
        back = read_channel_response(tmp, export.seed_id, time=when)
        check = verify_lvl_response(
            export, back.response, gain_tol=gain_tol, phase_tol_deg=phase_tol_deg
        )
        if not check.ok:
            worst = check.worst()
            raise SolverError(
                "LVL stage read back: "
                f"{100 * worst['max_gain_error']:.2f} % at {worst['at_hz']:.3g} Hz, "
                f"{worst['max_phase_error_deg']:.2f} deg at {worst['phase_at_hz']:.3g} Hz; "
                f"needed: within {100 * gain_tol:g} % and {phase_tol_deg:g} deg of the model "
                f"over {export.band_hz[0]:g}-{export.band_hz[1]:g} Hz; nothing written. "
                + rational_limit(
                    export.config,
                    float(worst["at_hz"]),
                    refit=export.refit,
                )
            )
    return check
