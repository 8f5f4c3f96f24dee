"""The posterior-predictive transfer function of a joint inversion: the gain from ground motion
to the platform's, along x, for grounds drawn from the posterior, and its band.

For ``n`` posterior samples (drawn by weight from a Monte Carlo result, at random from a
chain's), the transfer function on each one's physical ground
(:func:`~seislvl.frequency.transfer.frequency_response` with ``ground=``, Eq. 14 with the
feet's impedances); the band is the quantiles of the gain at each frequency.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seislvl.canvas import Plot, new_figure, returns_plot
from seislvl.errors import ConfigError, DataError
from seislvl.frequency.instrument_ground import instrument_response_on_ground
from seislvl.frequency.joint_fields import ground_fields
from seislvl.frequency.joint_summary import QUANTILES
from seislvl.frequency.transfer import frequency_response
from seislvl.ground.site import with_ground_fields

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from seislvl.model import LVLConfig

__all__ = ["PredictiveTransfer", "predictive_transfer"]


@dataclass(frozen=True)
class PredictiveTransfer:
    """The posterior-predictive gain, platform x per ground x.

    Attributes
    ----------
    freq_hz
        (n_freq,) frequencies [Hz].
    gain
        (5, n_freq) the quantiles :data:`~seislvl.frequency.joint_summary.QUANTILES` of
        ``|H|`` over the samples.
    samples
        How many posterior samples were solved.
    seed
        Seed of their choice.
    """

    freq_hz: NDArray[np.float64]
    gain: NDArray[np.float64]
    samples: int
    seed: int | None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view."""
        return {"freq_hz": self.freq_hz.tolist(), "quantiles": list(QUANTILES),
                "gain": self.gain.tolist(), "samples": self.samples, "seed": self.seed}  # fmt: skip

    def format_text(self) -> str:
        """Where the median gain peaks, and the 95 % band of the peak gain."""
        k = int(np.argmax(self.gain[2]))
        return (f"posterior-predictive gain (platform x per ground x) over {self.samples} "
                f"samples: median peak {self.gain[2, k]:.3g} at {self.freq_hz[k]:.4g} Hz, "
                f"95 % band {self.gain[0, k]:.3g}-{self.gain[4, k]:.3g} there")  # fmt: skip

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Axes | None = None) -> Plot:
        """The median gain with its 68 % and 95 % bands, log scale; returns the Plot."""
        ax = new_figure((6.0, 3.6)).subplots() if ax is None else ax
        ax.fill_between(self.freq_hz, self.gain[0], self.gain[4], color="C0", alpha=0.2,
                        label="95 %")  # fmt: skip
        ax.fill_between(self.freq_hz, self.gain[1], self.gain[3], color="C0", alpha=0.4,
                        label="68 %")  # fmt: skip
        ax.plot(self.freq_hz, self.gain[2], color="C0", label="median")
        ax.set_yscale("log")
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("|H| platform x / ground x")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize="small")
        return ax


def predictive_transfer(
    config: LVLConfig | None,
    result: Any,
    freq_hz: ArrayLike,
    *,
    samples: int = 40,
    seed: int | None = 0,
    instrument: Any = None,
) -> PredictiveTransfer:
    """The posterior-predictive transfer function of ``result`` (module docstring).

    Parameters
    ----------
    config : LVLConfig
        The LVL the result was inverted on.
    result : JointResult or JointMCMCResult
        A joint inversion that reports intervals.
    freq_hz : array_like of float
        Frequencies [Hz], > 0.
    samples : int, keyword-only, default 40
        Posterior samples solved, 2 to 1000 (about 20 ms each on 500 frequencies).
    seed : int or None, keyword-only, default 0
        Seed of the choice of samples.
    instrument : Instrument, keyword-only, optional
        A described instrument the result was inverted on
        (:func:`~seislvl.frequency.instrument_joint.instrument_joint_inversion`), in place
        of ``config`` (which is then not used): its platform's gain on each sample's ground
        (:func:`~seislvl.frequency.instrument_ground.instrument_response_on_ground`).

    Returns
    -------
    PredictiveTransfer

    Raises
    ------
    DataError
        If the result reports no interval (too few effective samples, or a chain that has
        not converged): there is no posterior to predict from.
    ConfigError
        For a bad ``samples`` or frequencies.
    """
    if not (isinstance(samples, int) and 2 <= samples <= 1000):
        raise ConfigError("samples", samples, "an integer, 2 to 1000")
    if all(v is None for v in result.summary.values()):
        raise DataError("result", "no intervals", "a posterior that reports intervals (enough "
                        "effective samples, or a converged chain)")  # fmt: skip
    f = np.asarray(freq_hz, dtype=float)
    if f.ndim != 1 or f.size < 2 or not np.all(np.isfinite(f) & (f > 0)):
        raise ConfigError("freq_hz", "array", "two or more finite frequencies > 0")
    rng = np.random.default_rng(seed)
    n_all = next(iter(result.samples.values())).size
    w = getattr(result, "weights", None)
    pick = rng.choice(n_all, samples, replace=True, p=None if w is None else w / w.sum())
    # what the priors fix, and what they leave out (as their draws: no damping of that kind)
    fixed = {"xi": 0.0, "structure_q": math.inf}
    fixed |= {p: float(pr.low) for p, pr in result.priors.priors.items() if pr.kind == "fixed"}
    gains = np.empty((samples, f.size))
    for row, k in enumerate(pick):
        values = {p: _value(result.samples, p, int(k), fixed)
                  for p in ground_fields(result.priors.priors)}  # fmt: skip
        ground = with_ground_fields(result.priors.base, **values)
        if instrument is None:
            h = frequency_response(config, f, ground=ground).values
        else:
            h = instrument_response_on_ground(instrument, ground, f).values
        gains[row] = np.abs(h[0, 0])
    return PredictiveTransfer(f, np.quantile(gains, QUANTILES, axis=0), samples, seed)


def _value(samples: dict[str, NDArray], name: str, k: int, fixed: dict[str, float]) -> Any:
    """Sample ``k``'s ``name``: a float, each foot's three (``name.1`` ...), or fixed."""
    if name in samples:
        return float(samples[name][k])
    if f"{name}.1" in samples:
        return tuple(float(samples[f"{name}.{i}"][k]) for i in (1, 2, 3))
    return fixed[name]
