"""The LVL stage of one channel, exported to StationXML and verified (Sects. 5.2, 7).

:func:`lvl_channel_export` builds the stage for a channel, with the channel's orientation
from the inventory: the poles and zeros of the model (:func:`~seislvl.response.lvl_poles_zeros`),
reduced to a minimal realisation for the band, first in a copy of the channel's inventory.
:func:`write_lvl_inventory` writes, reads back and checks it with ObsPy and SciPy against the
model (:func:`verify_lvl_response`); a failure says why (``response.rational``).
"""

from __future__ import annotations

import copy
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, new_figure, returns_plot
from seislvl.errors import ConfigError, SeislvlDeprecationWarning, SolverError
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
from seislvl.response.stage import append_lvl_stage, lvl_response_stage, sensitivity_note

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = [
    "VERIFIED_BY",
    "LVLExport",
    "ResponseCheck",
    "lvl_channel_export",
    "verify_lvl_response",
    "write_lvl_inventory",
]

#: The evaluations :func:`verify_lvl_response` compares with the model.
VERIFIED_BY = ("obspy_response", "obspy_stage", "scipy_freqs_zpk")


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
            "max_singularity_rad_s": float(
                np.abs(np.concatenate([self.poles_zeros.poles, self.poles_zeros.zeros])).max()
            ),
        }

    def format_text(self) -> str:
        """The stage, where the sensor's axis came from and the overall sensitivity."""
        st = self.stage
        note = sensitivity_note(self.original_response, self.inventory, self.seed_id)
        return (
            f"{self.seed_id} with an LVL stage ({self.sensor}, {len(st.poles)} poles, "
            f"{len(st.zeros)} zeros, A0 {st.normalization_factor:.6g} at "
            f"{st.normalization_frequency:g} Hz, stage gain {st.stage_gain:.6g}; "
            f"{self.poles_zeros.q_text})\norientation: {self.orientation}\n{note}"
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
    sens = channel.response.instrument_sensitivity
    f_norm = float(sens.frequency) if sens is not None and sens.frequency else 1.0
    if not (band_hz[0] <= f_norm <= 0.1 * float(f_h[0])):
        f_norm = 0.1 * float(f_h[0])  # flat band: a decade below the lower resonance
    stage = lvl_response_stage(pz, normalization_frequency_hz=f_norm)
    inv = append_lvl_stage(channel.inventory, channel.seed_id, stage)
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
    )


def _stage_response(stage: Any) -> Any:
    """A one-stage ObsPy ``Response`` (its sensitivity is the stage's, so evalresp's
    sensitivity check agrees)."""
    from obspy.core.inventory.response import InstrumentSensitivity, Response

    sens = InstrumentSensitivity(
        value=abs(stage.stage_gain),
        frequency=stage.stage_gain_frequency,
        input_units=stage.input_units,
        output_units=stage.output_units,
    )
    return Response(instrument_sensitivity=sens, response_stages=[copy.deepcopy(stage)])


@dataclass(frozen=True)
class ResponseCheck:
    """How a written response compares with the model over the export's band.

    Attributes
    ----------
    band_hz
        The band compared [Hz].
    gain_tol, phase_tol_deg
        The limits: relative gain error and phase error [deg].
    freq_hz
        The frequencies compared [Hz].
    ratios
        For each evaluation of :data:`VERIFIED_BY`, the complex ratio of the evaluated
        response to the model's.
    """

    band_hz: tuple[float, float]
    gain_tol: float
    phase_tol_deg: float
    freq_hz: NDArray[np.float64]
    ratios: dict[str, NDArray[np.complex128]]

    def errors(self, name: str) -> dict[str, float]:
        """The worst gain error (fraction) and phase error [deg] of one evaluation, and the
        frequencies [Hz] where they occur."""
        ratio = self.ratios[name]
        g = np.abs(np.abs(ratio) - 1)
        ph = np.abs(np.degrees(np.angle(ratio)))
        return {
            "max_gain_error": float(g.max()),
            "at_hz": float(self.freq_hz[np.argmax(g)]),
            "max_phase_error_deg": float(ph.max()),
            "phase_at_hz": float(self.freq_hz[np.argmax(ph)]),
        }

    @property
    def ok(self) -> bool:
        """Every evaluation within both limits."""
        return all(
            e["max_gain_error"] <= self.gain_tol and e["max_phase_error_deg"] <= self.phase_tol_deg
            for e in map(self.errors, self.ratios)
        )

    def worst(self) -> dict[str, float]:
        """The errors of the evaluation furthest outside (or nearest to) its limits."""
        return max(
            map(self.errors, self.ratios),
            key=lambda e: (
                e["max_gain_error"] / self.gain_tol + e["max_phase_error_deg"] / self.phase_tol_deg
            ),
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view: the band, the limits, ``ok`` and each evaluation's errors."""
        return {
            "band_hz": list(self.band_hz),
            "gain_tol": self.gain_tol,
            "phase_tol_deg": self.phase_tol_deg,
            "ok": self.ok,
            **{name: self.errors(name) for name in self.ratios},
        }

    def format_text(self) -> str:
        """One line: the largest errors of the read-back against the limits."""
        w = self.worst()
        return (
            f"read back with ObsPy (and SciPy freqs_zpk): within {100 * w['max_gain_error']:.2f} % "
            f"and {w['max_phase_error_deg']:.2f} deg of the model over {self.band_hz[0]:g}-"
            f"{self.band_hz[1]:.1f} Hz (limits {100 * self.gain_tol:g} % and "
            f"{self.phase_tol_deg:g} deg): " + ("verified" if self.ok else "NOT verified")
        )

    def __str__(self) -> str:
        return self.format_text()

    def __getitem__(self, key: str) -> Any:
        """The :meth:`to_dict` entry (this was a dict until this release; it warns)."""
        warnings.warn(
            "verify_lvl_response returns a ResponseCheck: use .to_dict()[key], .ok or "
            ".errors(name)",
            SeislvlDeprecationWarning,
            stacklevel=2,
        )
        return self.to_dict()[key]

    @returns_plot
    def plot(self, ax: Axes | None = None) -> Plot:
        """The gain error [%] of each evaluation against frequency, with the limit dashed;
        returns the Plot."""
        ax = new_figure((6.0, 3.5)).subplots() if ax is None else ax
        for name, ratio in self.ratios.items():
            ax.semilogx(self.freq_hz, 100 * (np.abs(ratio) - 1), label=name)
        for sign in (-1, 1):
            ax.axhline(sign * 100 * self.gain_tol, color="0.4", ls="--", lw=1)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("gain / model - 1 [%]")
        ax.set_title(self.format_text().split(":")[0], fontsize="small")
        ax.legend(fontsize="small")
        ax.grid(True, which="both", alpha=0.3)
        return ax


def verify_lvl_response(
    export: LVLExport,
    response: Any,
    *,
    n_freq: int = 400,
    gain_tol: float = 0.02,
    phase_tol_deg: float = 2.0,
) -> ResponseCheck:
    """Compare a response holding the LVL stage with the model over the export's band.

    Three evaluations against seislvl's hysteretic LVL transfer function
    (:func:`channel_lvl_response`): ObsPy's evaluation of the whole response divided by the
    original response (``get_evalresp_response_for_frequencies``), ObsPy's evaluation of
    the LVL stage alone, and SciPy's ``freqs_zpk`` with ``k = A0 * stage_gain``.

    Parameters
    ----------
    export, response
        The export (:func:`lvl_channel_export`) and a response holding its stage first.
    n_freq, gain_tol, phase_tol_deg
        Log-spaced frequencies over the band, and the limits of :func:`write_lvl_inventory`.

    Returns
    -------
    ResponseCheck
        The ratio of each evaluation to the model; ``ok`` when all are within the
        tolerances.
    """
    f = np.geomspace(*export.band_hz, n_freq)
    model = channel_lvl_response(export.config, f, sensor=export.sensor, layout=export.layout)
    original = export.original_response.get_evalresp_response_for_frequencies(f, output="VEL")
    whole = response.get_evalresp_response_for_frequencies(f, output="VEL") / original
    stage = response.response_stages[0]
    alone = _stage_response(stage).get_evalresp_response_for_frequencies(f, output="VEL")
    k = stage.normalization_factor * stage.stage_gain
    zpk = zpk_response(stage.zeros, stage.poles, k, f)
    return ResponseCheck(
        (float(export.band_hz[0]), float(export.band_hz[1])),
        float(gain_tol),
        float(phase_tol_deg),
        f,
        {name: h / model for name, h in zip(VERIFIED_BY, (whole, alone, zpk), strict=True)},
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
        back = read_channel_response(tmp, export.seed_id)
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
                + rational_limit(export.config, float(worst["at_hz"]))
            )
    return check
