"""Batched forward model: the two horizontal resonances for many ground parameter sets.

The inversion of Sect. 5.1 needs the two horizontal platform resonances of the 21-DOF model
(Sect. 4.1, Eqs. 1-13) for very many ground parameter sets.  This module gives what
:meth:`seislvl.model.modes.Modes.horizontal_resonances` gives (the rule of
:func:`seislvl.model.horizontal.horizontal_pair_indices`: the pair, its margin, the ambiguous
and degenerate flags), for N draws at once, and certifies each answer; a draw whose
certificate fails is solved again with the 21-DOF solver
(:func:`seislvl.model.modes.eigenmodes`).

Exact condensation of the legs
------------------------------
The mass matrix (Eqs. 1, 4, 8, 9, 11-13) is block diagonal by body and only the legs' springs
depend on the ground (Eqs. 5, 10).  Each leg is joined to the platform by one point spring
(Eqs. 7-9, no moment) and stands on the ground by one point spring and the torque ``C_g``, so
it can be eliminated exactly: its (ux, theta_y), (uy, theta_x) and uz leave, at the attachment
point, a horizontal and a vertical spring whose stiffness depends on ``lambda = omega^2``,

    k_h(lambda) = kh_p - kh_p^2 v^T A(lambda)^-1 v,   v = (1, L/2),
    A = kh_p v v^T + kh_g w w^T + diag(0, C_g) - lambda diag(m, J),   w = (1, -L/2),
    k_v(lambda) = kv_p - kv_p^2 / (kv_p + kv_g - lambda m),

with ``dk/dlambda = -`` (the leg's kinetic energy per unit attachment displacement, squared;
Hellmann-Feynman).  With ``M_p = L L^T`` the platform block of the mass matrix and ``u_ic``
the rows of ``T(r_i) L^-T`` (attachment ``i``, component ``c``), the 21-DOF eigenproblem is the
exact, symmetric, nonlinear 6 x 6 problem

    T(lambda) y = (K(lambda) - lambda I) y = 0,   K(lambda) = sum_ic k_ic(lambda) u_ic u_ic^T,

whose solutions are the 21 modes; ``phi_platform = L^-T y`` and the mode's kinetic energy is
``E = y.y - y^T K'(lambda) y`` (platform plus legs).  The leg's response to an attachment
displacement ``a`` (translation ``w1 a``, tilt ``w2 a``, ``(w1, w2) = kh_p A^-1 v``; the foot
``(w1 - L/2 w2) a``; vertically ``kv_p a_z / (kv_p + kv_g - lambda m)``) gives what the rule
needs besides the shares: the mode's participation in rigid ground translation
``Gamma = phi^T M r`` and its strain energy in the foot-ground links.

Algorithm (per draw, the draws laid out across SIMD lanes)
-----------------------------------------------------------
1. Start: the problem linearised at ``lambda = 0`` (a Guyan pencil),
   ``K(0) y = lambda (I - K'(0)) y``, solved by Cholesky and a few sweeps of cyclic Jacobi:
   six eigenpairs within ~1e-4 in ``lambda`` of the six platform modes, and a basis ``Y`` in
   which ``T(lambda)`` is nearly diagonal.  ``y^T (I - K'(0)) y = 1``, so a start mode's
   horizontal share is ``|y_xy|^2``; the modes are sorted by it.  The Jacobi runs in
   float32 where the three feet differ and in float64 where they are alike, whose nearly
   degenerate pairs need its resolution (:func:`seislvl.ground.kernel.certified_pairs`).
2. Refinement of the three most horizontal start modes: Newton steps on ``lambda`` (two, more
   in a block where one has not converged), each with one inverse iteration
   ``T(lambda) z = alpha Y^-T e_j`` solved in the basis ``Y`` through the Schur complement of
   the mode's own (nearly singular) pivot, so that nearly degenerate modes keep their
   identity.  The step is ``alpha / E`` (the derivative of ``y^T T(lambda) y`` is ``-E``); two
   steps reach the round-off of ``T`` (~1e-14 relative, free of the leg-tilt stiffness,
   which the condensation removes).  Each step's vector is solved at the eigenvalue before
   its update, so the closest refined pair, where its relative gap is 1e-7 to 1e-3, takes
   its members from the null vectors of the 2 x 2 problem of its plane at their own
   eigenvalues (:mod:`seislvl.ground.pair_plane`; without it a pair split by 4e-6 was
   mixed by 1e-4 degrees).  Each refined mode's participation and ground strain energy
   follow from its legs (:func:`seislvl.ground.lanes.participation`).
3. The rule on the refined modes: shares ``s = |y_xy|^2 / E`` (the platform's translations
   and rotations are uncoupled in ``M_p``), along an axis ``n`` ``(n . y_xy)^2 / E``, peaks
   ``lambda |n . y_xy| |n . Gamma| / G`` (``G`` twice the ground strain energy; per unit Q,
   up to ``1 / sqrt(M_p)``); the first resonance gated by ``s``, chosen by its peak along
   its azimuth; the second gated by the share across it, chosen by its peak across it; then
   each one's runner-up along its azimuth, the margin and the flags.
4. The draws whose certificate (below) fails, ~4 % of per-foot draws over the prior ranges
   (most on a margin; 0.4 % for :func:`horizontal_frequencies`, which certifies the pair
   without the margins: they do not change it), are solved again from a start with twice
   the Jacobi sweeps and three Newton steps, refining all six platform modes; the few that
   still fail are solved with :func:`seislvl.model.modes.eigenmodes`.
5. With the links' loss (:class:`~seislvl.ground.link_loss.LinkLoss`), the pair is found
   and certified as without it (three modes refined), the other three platform modes are
   refined by one Newton step each for the loss's coupling only (within 1e-6 of their
   converged eigenvalues, most at round-off: ``tests/test_refine.py``), and the pair's
   quality factors follow from each
   link's share of its strain energy with an estimate of the change the loss's coupling of
   the modes makes (:mod:`seislvl.ground.loss_lanes`; the draws of step 4's last solver by
   :func:`seislvl.ground.link_loss.modal_loss`).

Certificate
-----------
The certificate proves that the exact eigenproblem's answer under the rule is this one.  The
shares of all 21 modes sum to exactly 2 (``sum_modes h h^T = M_p^-1 I`` on the platform's
horizontal translations), and along any horizontal unit vector to exactly 1.  With ``R`` the
refined modes, no other mode can have ``s > 2 - sum_R s`` nor a share along ``n`` above
``1 - sum_R (share along n)``: an unrefined mode can pass neither a gate nor the contender
limit of a margin when that bound lies below it.  A draw is certified when

* every refined mode has converged (Newton's last step below 1e-9 relative), within 1e-3 of
  its start value where some modes are left unrefined, and the refined eigenvalues are
  distinct (relative gap >= 1e-6, unrefined modes taken at their start values less 1e-3),
  but for one pair; that pair is on one side of the rule's degeneracy limit
  (:data:`seislvl.model.horizontal.DEGENERATE_REL_GAP`) by ``8 x`` this solver's error; a
  degenerate pair's two vectors must be distinct (``I - K'``-orthogonal) and are turned onto
  +X as :mod:`seislvl.model.modes` does when both are clearly horizontal in any basis of
  their plane, or bounded by their plane's largest share (below every gate and contender
  limit) when neither is;
* the eigen-residual ``|T(lambda) z| / (lambda |z|)`` of each returned mode is below 1e-10;
* every gate is clear of every refined share and of the unrefined bound by ``2 delta``; the
  chosen peak exceeds the next candidate's by the peaks' relative errors
  ``2 delta (1 + 1/share)`` (or the first resonance and the next each name the other); every
  margin's contender limit, runner-up and the ambiguity limit are clear by the same errors.

``delta = 1e-9 + 10 big / g + 12 big_pair / g_pair``, with ``big = 64 eps lambda_top + |step|
lambda`` (this solver's own error: the last Newton step and the round-off of ``T``, whose
entries are of the size of the largest refined eigenvalue ``lambda_top``; within the closest
pair's plane in the start basis, of the size of the pair's own, ``big_pair``), ``g`` the
smallest gap between the refined eigenvalues but the closest pair's, to the unrefined start
values, and half that to the legs' own modes with their top held, ``g_pair`` the closest
pair's gap when it is not degenerate.  The uncertified draws (none per 1e6 per-foot or
shared-foot draws on the fig13 geometry, 4 per 1e6 on fig14; `benchmarks/bench_forward.py`
prints the count) are solved with :func:`seislvl.model.modes.eigenmodes`; their number is
:attr:`HorizontalModes.n_fallback`.  That solver's frequencies agree with this one's to
1e-11 or better and its directions to ``eps sqrt(lambda_max / lambda) / gap`` (within 1e-3
degrees of 50-digit arithmetic for a pair split by 1e-9, 1e-4 above 1e-8), where this one is
within 1e-5 degrees for the pairs of feet alike split by 1e-9 to 1e-7 and within 1e-8 degrees
for per-foot pairs split by 1e-5 (tested); per-foot draws whose pair is split by less than
1e-7 (feet nearly alike) are taken from the float64 second pass (code 11 after the first).

The compiled code is in five modules: :mod:`seislvl.ground.lanes` (steps 1-2, the
participation and the eigen-residual), :mod:`seislvl.ground.pair_plane` (a close pair's
directions), :mod:`seislvl.ground.certificate` (step 3 and the certificate),
:mod:`seislvl.ground.loss_lanes` (step 5) and :mod:`seislvl.ground.kernel` (the parallel
driver and step 4's second pass).
They are compiled with Numba on first use and cached on disk (``cache=True``).  Requires
finite platform-leg stiffnesses and ``kr_p = 0`` (the paper's joint).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seislvl.deprecation import keyword_only
from seislvl.errors import ConfigError
from seislvl.ground.link_loss import Q_SAFETY, LinkLoss, modal_loss
from seislvl.ground.pair_result import Q_COUPLING_LIMIT, HorizontalModes
from seislvl.model import LVLConfig, eigenmodes, lvl_bodies, mass_matrix
from seislvl.model.matrices import point_transforms

__all__ = [
    "Q_COUPLING_LIMIT",
    "ForwardGeometry",
    "HorizontalModes",
    "forward_geometry",
    "horizontal_frequencies",
    "horizontal_modes",
]


@dataclass(frozen=True)
class ForwardGeometry:
    """Everything of a configuration the batched solver needs but the ground parameters.

    Attributes
    ----------
    u
        (9, 6) platform displacement rows at the attachments, ``T(r_i) L^-T`` with
        ``M_p = L L^T`` (legs 1-3 x components x, y, z).
    p_h
        (2, 6) rows of ``L^-T`` giving the platform's x and y translation.
    platform_mass_kg
        Platform mass.
    legs
        (3, 5): per leg ``kh_p, kv_p, m, J_tilt, L/2``.
    config
        The configuration (for the draws solved with the full 21-DOF solver).
    """

    u: NDArray[np.float64]
    p_h: NDArray[np.float64]
    platform_mass_kg: float
    legs: NDArray[np.float64]
    config: LVLConfig


def forward_geometry(config: LVLConfig) -> ForwardGeometry:
    """Precompute the ground-independent part of ``config`` for :func:`horizontal_modes`.

    Raises
    ------
    ConfigError
        If a platform-leg stiffness is infinite or ``kr_p`` is not zero.
    """
    if any(x != 0 for x in config.kr_p):
        raise ConfigError("kr_p", config.kr_p, "0 for the batched solver (the paper's joint)")
    for name, values in (("kh_p", config.effective_kh_p), ("kv_p", config.kv_p)):
        if not all(math.isfinite(x) and x > 0 for x in values):
            raise ConfigError(name, values, "finite and > 0 for the batched solver")
    b = lvl_bodies(config)
    t = point_transforms(b.attachment_m - b.platform_cg_m).reshape(9, 6)
    m_pp = mass_matrix(config)[:6, :6]
    l_inv = np.linalg.inv(np.linalg.cholesky(m_pp))
    legs = np.column_stack(
        [
            config.effective_kh_p,
            config.kv_p,
            b.leg_masses_kg,
            b.leg_tilt_inertia_kg_m2,
            np.array(config.leg_lengths_m) / 2,
        ]
    )
    return ForwardGeometry(
        u=np.ascontiguousarray(t @ l_inv.T),
        p_h=np.ascontiguousarray(l_inv.T[0:2]),
        platform_mass_kg=float(b.platform_mass_kg),
        legs=np.ascontiguousarray(legs),
        config=config,
    )


def _per_foot(name: str, values: ArrayLike, n: int | None) -> NDArray[np.float64]:
    arr = np.asarray(values, dtype=float)
    if arr.ndim == 1:
        arr = np.repeat(arr[:, None], 3, axis=1)
    elif arr.ndim == 0:
        arr = np.full((1 if n is None else n, 3), float(arr))
    if arr.ndim != 2 or arr.shape[1] != 3 or (n is not None and arr.shape[0] != n):
        raise ConfigError(name, arr.shape, f"(N,) or (N, 3) with N = {n}")
    # two reductions without temporaries (a NaN makes both NaN, and fails the test)
    if arr.size and not (arr.min() > 0.0 and arr.max() < np.inf):
        bad = arr[~(np.isfinite(arr) & (arr > 0))].ravel()[0]
        raise ConfigError(name, float(bad), "finite and > 0")
    return np.ascontiguousarray(arr)


@keyword_only("kh_g", "c_g", "kv_g")
def horizontal_frequencies(
    geometry: ForwardGeometry | LVLConfig,
    *,
    kh_g: ArrayLike,
    c_g: ArrayLike,
    kv_g: ArrayLike,
) -> NDArray[np.float64]:
    """The two horizontal platform frequencies for N ground parameter sets.

    Parameters
    ----------
    geometry
        :func:`forward_geometry` of a configuration (or the configuration itself).
    kh_g, c_g, kv_g
        (N,) values shared by the three feet, or (N, 3) per foot [N/m, N m/rad, N/m]; a
        scalar ``kv_g`` is used for every draw.

    Returns
    -------
    ndarray, shape (N, 2)
        Lower and upper horizontal frequency [Hz], as
        ``eigenmodes(config).horizontal_frequencies_hz`` (see :func:`horizontal_modes`).
        The same as ``horizontal_modes(...).horizontal_frequencies_hz``, sooner: the margins,
        which do not change the pair, are neither computed nor certified.

    Raises
    ------
    ConfigError
        For non-positive, non-finite or mis-shaped parameters.
    """
    return _solve(geometry, kh_g, c_g, kv_g, margins=False, frequencies_only=True)


@keyword_only("kh_g", "c_g", "kv_g")
def horizontal_modes(
    geometry: ForwardGeometry | LVLConfig,
    *,
    kh_g: ArrayLike,
    c_g: ArrayLike,
    kv_g: ArrayLike,
    loss: LinkLoss | None = None,
    margins: bool = True,
) -> HorizontalModes:
    """Frequencies, directions and margins of the two horizontal modes of N parameter sets.

    The pair is the one :meth:`seislvl.model.modes.Modes.horizontal_resonances` names.  Each
    draw's answer is certified (eigen-residuals, share sums and margins, see the module
    docstring); the draws that fail are solved with :func:`seislvl.model.modes.eigenmodes`.

    Parameters
    ----------
    geometry
        :func:`forward_geometry` of a configuration (or the configuration itself).
    kh_g, c_g, kv_g
        (N,) values shared by the three feet, or (N, 3) per foot [N/m, N m/rad, N/m]; a
        scalar ``kv_g`` is used for every draw.
    loss
        The links' quality factors: with them, each mode's Q
        (:attr:`HorizontalModes.quality_factor`).
    margins
        False: the margins are neither computed nor certified (NaN; the pair is the same),
        as :func:`horizontal_frequencies`, sooner.

    Returns
    -------
    HorizontalModes

    Raises
    ------
    ConfigError
        For non-positive, non-finite or mis-shaped parameters or quality factors.

    Notes
    -----
    Each mode's Q is ``1 / sum_e eta_e U_e / U`` over the links' loss factors
    ``eta_e = 1 / Q_e`` and strain energies (first order in the loss factors;
    :mod:`seislvl.ground.loss_lanes`); with one ground Q (Sect. 4.1) it is
    ``Q / ground_share``.  :attr:`HorizontalModes.q_coupling` estimates how far the loss's
    coupling of the modes moves it from the complex eigenvalue of the 21-DOF model with
    ``K_e (1 + i eta_e)``; a draw above :data:`Q_COUPLING_LIMIT` is flagged
    (:attr:`HorizontalModes.q_coupled`).  With a loss the pair is the one found without it;
    the other three platform modes, which the estimate needs, are refined by one Newton step
    each.
    """
    return _solve(geometry, kh_g, c_g, kv_g, margins=margins, loss=loss)


def _solve(
    geometry: ForwardGeometry | LVLConfig,
    kh_g: ArrayLike,
    c_g: ArrayLike,
    kv_g: ArrayLike,
    *,
    margins: bool,
    loss: LinkLoss | None = None,
    frequencies_only: bool = False,
) -> HorizontalModes | NDArray[np.float64]:
    """:func:`horizontal_modes`, its margins certified where ``margins`` (else NaN, and
    ``ambiguous`` only where a pair member is degenerate with another mode, but on the draws
    the 21-DOF solver answers); where ``frequencies_only``, only the (N, 2) frequencies."""
    geo = forward_geometry(geometry) if isinstance(geometry, LVLConfig) else geometry
    kh = _per_foot("kh_g", kh_g, None)
    n = kh.shape[0]
    cg = _per_foot("c_g", c_g, n)
    kv = _per_foot("kv_g", kv_g, n)
    if not (loss is None or isinstance(loss, LinkLoss)):
        raise ConfigError("loss", loss, "a LinkLoss (the links' Q) or None")
    eta = None if loss is None else loss.loss_factors(n)
    # the compiled kernel (Numba) is loaded where it is used, not with the package: a
    # command that needs only the ground's description does not load it
    from seislvl.ground.kernel import certified_pairs

    cols, code = certified_pairs(
        geo.u, geo.legs, kh, cg, kv, platform_mass_kg=geo.platform_mass_kg, margins=margins,
        loss=eta, frequencies_only=frequencies_only,
    )  # fmt: skip
    failed = np.flatnonzero(code != 0)
    for j in failed:
        draw = replace(geo.config, kh_g=tuple(kh[j]), c_g=tuple(cg[j]), kv_g=tuple(kv[j]))
        m = eigenmodes(draw)
        pair = m.horizontal_resonances()
        idx = list(pair.indices)
        cols.frequency_hz[j] = m.frequencies_hz[idx]
        if frequencies_only:
            continue
        cols.direction_deg[j] = m.direction_deg[idx]
        cols.margin[j] = pair.margin.ravel()
        cols.flags[j] = int(pair.ambiguous) | 2 * int(pair.degenerate)
        if eta is not None:
            loss_j = modal_loss(m, draw, (idx[0], idx[1]), eta[min(j, len(eta) - 1)])
            cols.ground_share[j] = loss_j[:2]
            cols.loss_factor[j] = loss_j[2:4]
            cols.q_change[j] = loss_j[4]
    if frequencies_only:  # horizontal_frequencies: the kernel wrote the frequencies only
        return cols.frequency_hz
    # the kernel's arrays are the result's fields
    flags = cols.flags.astype(np.int64)
    lossy = eta is not None
    with np.errstate(divide="ignore"):  # a lossless mode: Q inf
        quality = 1.0 / cols.loss_factor if lossy else None
    return HorizontalModes(
        horizontal_frequencies_hz=cols.frequency_hz,
        direction_deg=cols.direction_deg,
        margin=cols.margin.reshape(n, 2, 2),
        ambiguous=(flags & 1).astype(bool),
        degenerate=(flags & 2).astype(bool),
        n_fallback=int(failed.size),
        ground_share=cols.ground_share if lossy else None,
        quality_factor=quality,
        q_coupling=Q_SAFETY * cols.q_change if lossy else None,
    )
