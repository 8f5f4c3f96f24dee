"""Hysteretic loss of the LVL's links, for the quality factors of the batched forward model.

The paper gives the ground's springs a loss ``K_g (1 + i/Q)`` and fits one ``Q``
(Sect. 4.1).  :class:`LinkLoss` names a quality factor per kind of link: each foot's
horizontal spring ``kh_g``, its torque ``C_g`` and its vertical spring ``kv_g`` (Eqs. 5, 10),
and the platform-leg springs (Eqs. 7-9, the legs' structural loss).  The pair's quality
factors follow from each link's share of the mode's strain energy
(:mod:`seislvl.ground.loss_lanes`); :func:`modal_loss` gives the same numbers from the
21-DOF modes, for the draws the 21-DOF solver answers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seislvl.errors import ConfigError
from seislvl.model import LVLConfig
from seislvl.model.matrices import ground_link_mask, link_rows, link_stiffness
from seislvl.model.mode_set import Modes

__all__ = ["Q_MIN", "Q_SAFETY", "LinkLoss", "modal_loss"]

#: Factor on the estimated change of Q by the modes' coupling
#: (:attr:`seislvl.ground.forward.HorizontalModes.q_coupling`): the legs' modes are taken
#: with their top held and far modes to leading order.  Against the complex eigenvalues of
#: the 21-DOF model the change reached 2.9 times the bare estimate on feet alike with a Q
#: per foot (the pair's two Q compared as a set) and 1.6 times it on per-foot grounds
#: (``benchmarks/bench_link_loss.py``, 300 draws per loss).
Q_SAFETY = 4.0


@dataclass(frozen=True, eq=False)
class LinkLoss:
    """Quality factors of the links (``math.inf``: lossless), each >= 1 (the modal strain
    energy method is first order in the loss factors ``1/Q``).

    Attributes
    ----------
    kh_g_q, c_g_q, kv_g_q
        Q of each foot's horizontal spring, torque and vertical spring: a scalar, (N,) per
        draw or (N, 3) per draw and foot.
    structure_q
        Q of the platform-leg springs (the legs' structural loss): a scalar or (N,).
    """

    kh_g_q: ArrayLike = math.inf
    c_g_q: ArrayLike = math.inf
    kv_g_q: ArrayLike = math.inf
    structure_q: ArrayLike = math.inf

    def __post_init__(self) -> None:
        for name, feet in _FIELDS:
            _values(name, getattr(self, name), feet)

    @classmethod
    def ground(cls, q: ArrayLike, *, structure_q: ArrayLike = math.inf) -> LinkLoss:
        """The paper's loss: one ``q`` on every foot-ground link (Sect. 4.1), and optionally
        the legs' ``structure_q``."""
        return cls(kh_g_q=q, c_g_q=q, kv_g_q=q, structure_q=structure_q)

    def loss_factors(self, n: int) -> NDArray[np.float64]:
        """(1, 10) or (n, 10) C-contiguous loss factors ``1/Q`` in the order of
        :data:`seislvl.ground.loss_lanes.LOSS_COLUMNS`.

        Raises
        ------
        ConfigError
            For a Q that is not >= :data:`Q_MIN` (``inf`` allowed), a shape other than
            scalar, (n,) or (n, 3) ((n,) or scalar for ``structure_q``), or no lossy link.
        """
        cols = [_eta(name, getattr(self, name), n, feet) for name, feet in _FIELDS]
        rows = max(c.shape[0] for c in cols)
        eta = np.empty((rows, 10))
        for k in range(3):
            eta[:, k:9:3] = cols[k]
        eta[:, 9] = cols[3][:, 0]
        if not np.any(eta > 0):
            raise ConfigError("loss", "every Q inf", "at least one finite Q (a lossy link)")
        return np.ascontiguousarray(eta)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view (``None`` for a lossless, infinite Q)."""

        def plain(x: ArrayLike) -> Any:
            a = np.asarray(x, dtype=float)
            return np.where(np.isinf(a), None, a).tolist()

        return {name: plain(getattr(self, name)) for name, _ in _FIELDS}


_FIELDS = (("kh_g_q", True), ("c_g_q", True), ("kv_g_q", True), ("structure_q", False))


#: Smallest quality factor taken.
Q_MIN = 1.0


def _values(name: str, q: ArrayLike, feet: bool) -> NDArray[np.float64]:
    """``q`` as a float array of at most 2 (feet) or 1 dimensions, each >= Q_MIN or inf."""
    allowed = f"a number >= {Q_MIN:g} (inf: lossless), or an array of them"
    if q is None or isinstance(q, (str, bytes, bool, np.bool_)):
        raise ConfigError(name, q, allowed)
    try:
        a = np.asarray(q, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError(name, q, allowed) from None
    if a.ndim > (2 if feet else 1) or a.size == 0:
        raise ConfigError(name, a.shape, "a scalar, (N,)" + (" or (N, 3)" if feet else ""))
    bad = ~(a >= Q_MIN)
    if np.any(bad):
        raise ConfigError(name, float(a[bad][0]), f">= {Q_MIN:g} (inf: lossless)")
    return a


def _eta(name: str, q: ArrayLike, n: int, feet: bool) -> NDArray[np.float64]:
    """``1/q`` as (1 or n, 3) per foot (or (1 or n, 1))."""
    a = _values(name, q, feet)
    width = 3 if feet else 1
    if a.ndim == 0:
        a = np.full((1, width), float(a))
    elif a.ndim == 1 and a.shape[0] == n:
        a = np.repeat(a[:, None], width, axis=1)
    elif not (feet and a.shape == (n, 3)):
        shapes = f"scalar, ({n},) or ({n}, 3)" if feet else f"scalar or ({n},)"
        raise ConfigError(name, a.shape, shapes)
    return 1.0 / a


def modal_loss(
    modes: Modes, config: LVLConfig, pair: tuple[int, int], eta: NDArray[np.float64]
) -> NDArray[np.float64]:
    """The pair's modal loss from 21-DOF modes, as :func:`seislvl.ground.loss_lanes.pair_loss`.

    Parameters
    ----------
    modes
        :func:`seislvl.model.modes.eigenmodes` of ``config`` (21 DOF, mass-normalised).
    config
        The configuration (its links).
    pair
        The indices of the pair (lower, upper).
    eta
        (10,) loss factors (:meth:`LinkLoss.loss_factors`).

    Returns
    -------
    ndarray, shape (5,)
        The ground's share of each mode's strain energy, their loss factors and the estimate
        of the relative change of their Q by their coupling to every other mode.

    Notes
    -----
    Link ``e`` of stiffness ``w_e`` and extension ``d_e = B_e phi`` (:func:`link_rows`)
    stores ``w_e d_e^2`` (twice its energy); the mode's total is ``lambda``, and
    ``C = D^T diag(w eta) D`` the loss between the modes.
    """
    w = link_stiffness(config).reshape(3, 10)
    per_link = np.empty((3, 10))
    per_link[:, :3] = eta[9]
    per_link[:, 3:5] = eta[0:9:3, None]
    per_link[:, 5] = eta[2:9:3]
    per_link[:, 6:8] = 0.0  # kr_p = 0 (forward_geometry): no link
    per_link[:, 8:] = eta[1:9:3, None]
    w = np.where(np.isfinite(w), w, 0.0).ravel()
    d = link_rows(config) @ modes.shapes
    lam = (2 * np.pi * modes.frequencies_hz) ** 2
    c = d.T @ ((w * per_link.ravel())[:, None] * d)
    out = np.empty(5)
    worst = 0.0
    for slot, a in enumerate(pair):
        out[slot] = w[ground_link_mask()] @ d[ground_link_mask(), a] ** 2 / lam[a]
        out[2 + slot] = c[a, a] / lam[a]
        if not c[a, a] > 0:  # lossless: exactly so without a lossy link, else not bounded
            worst = max(worst, 0.0 if not np.any(eta > 0) else np.inf)
            continue
        other = (np.arange(lam.size) != a) & (c[a] != 0)
        # each other mode's 2 x 2 problem with this one (seislvl.ground.loss_lanes); an
        # exactly degenerate one moves c_aa by +-c
        half = 0.5 * ((lam[a] - lam[other]) + 1j * (c[a, a] - np.diag(c)[other]))
        cn = np.abs(c[a, other])
        same = half == 0
        x = cn / np.where(same, 1.0, half)
        delta = np.where(same, 1j * cn, -half * x * x / (1 + np.sqrt(1 - x * x)))
        part = np.abs(delta.real) / lam[a] + np.abs(delta.imag) / c[a, a]
        worst = max(worst, float(np.sum(np.where(same, cn / lam[a] + cn / c[a, a], part))))
    out[4] = worst
    return out
