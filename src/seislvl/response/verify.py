"""How a response holding the LVL stage compares with the model (Sects. 5.2, 7): ObsPy's
evaluation of the whole response and of the stage alone, and SciPy's ``freqs_zpk``, each
divided by seislvl's hysteretic LVL transfer function."""

from __future__ import annotations

import copy
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, new_figure, returns_plot
from seislvl.errors import SeislvlDeprecationWarning
from seislvl.response.channel import channel_lvl_response
from seislvl.response.poles_zeros import zpk_response

if TYPE_CHECKING:
    from matplotlib.axes import Axes


__all__ = ["VERIFIED_BY", "ResponseCheck", "verify_lvl_response"]

#: The evaluations :func:`verify_lvl_response` compares with the model.
VERIFIED_BY = ("obspy_response", "obspy_stage", "scipy_freqs_zpk")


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
    export: Any,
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
        The export (an ``LVLExport``, :func:`~seislvl.response.lvl_channel_export`) and a
        response holding its stage first.
    n_freq, gain_tol, phase_tol_deg
        Log-spaced frequencies over the band, and the limits of
        :func:`~seislvl.response.write_lvl_inventory`.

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
