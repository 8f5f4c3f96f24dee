"""Batched forward model: the two horizontal eigenfrequencies for many ground parameter sets.

The mass matrix is fixed and only the legs' blocks of the stiffness depend on the ground
(:func:`seislvl.matrices.ground_stiffness_basis`).  Each leg hangs from one point spring, so it
can be condensed exactly onto the platform: eliminating a leg's (ux, theta_y), (uy, theta_x)
and uz leaves, at the attachment point, a horizontal and a vertical spring whose stiffness
depends on the eigenvalue ``lambda = omega^2``:

    k_h(lambda) = kh_p - kh_p^2 v^T A(lambda)^-1 v,   v = (1, L/2),
    A = kh_p v v^T + kh_g w w^T + diag(0, C_g) - lambda diag(m, J),   w = (1, -L/2),
    k_v(lambda) = kv_p - kv_p^2 / (kv_p + kv_g - lambda m).

The 21-DOF eigenproblem becomes the exact nonlinear 6 x 6 problem
``(sum_i,c k_ic(lambda) t_ic t_ic^T - lambda M_p) phi = 0`` (``t_ic`` the platform's
displacement rows at attachment ``i``), solved per draw in compiled code:

1. static condensation (``lambda = 0``), a 6 x 6 Jacobi eigen-solve, and the choice of the
   two horizontal platform modes by their kinetic energy (platform horizontal translation
   over the total, legs included), as :meth:`seislvl.modes.Modes.horizontal_pair` does;
2. Newton iterations on each of the two eigenvalues (the derivative is minus the legs'
   kinetic energy, Hellmann-Feynman), each with a two-vector shifted inverse iteration and a
   2 x 2 Rayleigh-Ritz step, so that nearly degenerate pairs keep their identity.

The result equals the full 21-DOF solver to 1e-9 relative or better; where a foot's torque
is very stiff (leg tilt modes near 10 kHz) the 21-DOF solver's own round-off,
``eps lambda_max / lambda``, reaches ~1e-9 and bounds the comparison.  The kernel is compiled
with Numba on first use and cached on disk, so later runs do not pay the compilation.
Requires finite platform-leg stiffnesses and ``kr_p = 0`` (the paper's joint).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray

from seislvl.bodies import lvl_bodies
from seislvl.config import LVLConfig
from seislvl.errors import ConfigError
from seislvl.matrices import mass_matrix, point_transforms

__all__ = [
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
        (9, 6) platform displacement rows at the attachments, ``L^-1 t_ic`` with
        ``M_p = L L^T`` (legs 1-3 x components x, y, z).
    p_h
        (2, 6) rows of ``L^-T`` giving the platform's x and y translation.
    platform_mass_kg
        Platform mass.
    legs
        (3, 5): per leg ``kh_p, kv_p, m, J_tilt, L/2``.
    config
        The configuration (for the rare draws solved with the full 21-DOF solver).
    """

    u: NDArray[np.float64]
    p_h: NDArray[np.float64]
    platform_mass_kg: float
    legs: NDArray[np.float64]
    config: LVLConfig


def forward_geometry(config: LVLConfig) -> ForwardGeometry:
    """Precompute the ground-independent part of ``config`` for :func:`horizontal_frequencies`.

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


@numba.njit(cache=True, error_model="numpy")
def _coefficients(lam, legs, kh_g, kv_g, c_g, k, dk):
    """k_ic(lambda) and dk_ic/dlambda for the 9 attachment springs."""
    for i in range(3):
        khp, kvp, m, jt, h = legs[i, 0], legs[i, 1], legs[i, 2], legs[i, 3], legs[i, 4]
        a11 = khp + kh_g[i] - lam * m
        a12 = (khp - kh_g[i]) * h
        a22 = (khp + kh_g[i]) * h * h + c_g[i] - lam * jt
        det = a11 * a22 - a12 * a12
        w1 = khp * (a22 - a12 * h) / det
        w2 = khp * (a11 * h - a12) / det
        kh = khp - khp * (w1 + h * w2)
        dkh = -(m * w1 * w1 + jt * w2 * w2)
        az = kvp + kv_g[i] - lam * m
        wz = kvp / az
        k[3 * i] = kh
        k[3 * i + 1] = kh
        k[3 * i + 2] = kvp - kvp * wz
        dk[3 * i] = dkh
        dk[3 * i + 1] = dkh
        dk[3 * i + 2] = -m * wz * wz


@numba.njit(cache=True, error_model="numpy")
def _assemble(u, k, a):
    for r in range(6):
        for c in range(r, 6):
            s = 0.0
            for j in range(9):
                s += k[j] * u[j, r] * u[j, c]
            a[r, c] = s
            a[c, r] = s


@numba.njit(cache=True, error_model="numpy")
def _jacobi(a, vals, vecs, n, max_sweeps):
    """Eigen-decomposition of the leading symmetric n x n block (cyclic Jacobi, at most
    ``max_sweeps`` sweeps); destroys it."""
    for r in range(n):
        for c in range(n):
            vecs[r, c] = 1.0 if r == c else 0.0
    for _sweep in range(max_sweeps):
        off = 0.0
        scale = 0.0
        for p in range(n):
            scale += a[p, p] * a[p, p]
            for q in range(p + 1, n):
                off += a[p, q] * a[p, q]
        if off <= 1e-14 * scale:
            break
        for p in range(n - 1):
            for q in range(p + 1, n):
                apq = a[p, q]
                if abs(apq) <= 1e-13 * math.sqrt(abs(a[p, p] * a[q, q])):
                    continue
                theta = (a[q, q] - a[p, p]) / (2.0 * apq)
                t = 1.0 / (abs(theta) + math.sqrt(theta * theta + 1.0))
                if theta < 0.0:
                    t = -t
                c = 1.0 / math.sqrt(t * t + 1.0)
                s = t * c
                for r in range(n):
                    arp = a[r, p]
                    arq = a[r, q]
                    a[r, p] = c * arp - s * arq
                    a[r, q] = s * arp + c * arq
                for r in range(n):
                    apr = a[p, r]
                    aqr = a[q, r]
                    a[p, r] = c * apr - s * aqr
                    a[q, r] = s * apr + c * aqr
                for r in range(n):
                    vrp = vecs[r, p]
                    vrq = vecs[r, q]
                    vecs[r, p] = c * vrp - s * vrq
                    vecs[r, q] = s * vrp + c * vrq
    for p in range(n):
        vals[p] = a[p, p]


@numba.njit(cache=True, error_model="numpy")
def _solve_k(a, sigma, y, z, m, nrhs):
    """z = (a - sigma I)^-1 y for ``nrhs`` right-hand sides (Gaussian elimination with
    partial pivoting); ``m`` is a (6, 6 + nrhs) scratch array."""
    n = 6
    for r in range(n):
        for c in range(n):
            m[r, c] = a[r, c]
        m[r, r] -= sigma
        for c in range(nrhs):
            m[r, n + c] = y[r, c]
    for col in range(n):
        piv = col
        best = abs(m[col, col])
        for r in range(col + 1, n):
            if abs(m[r, col]) > best:
                best = abs(m[r, col])
                piv = r
        if piv != col:
            for c in range(n + nrhs):
                tmp = m[col, c]
                m[col, c] = m[piv, c]
                m[piv, c] = tmp
        d = m[col, col]
        if d == 0.0:
            d = 1e-300
            m[col, col] = d
        for r in range(col + 1, n):
            f = m[r, col] / d
            if f != 0.0:
                for c in range(col, n + nrhs):
                    m[r, c] -= f * m[col, c]
    for rhs in range(nrhs):
        for r in range(n - 1, -1, -1):
            s = m[r, n + rhs]
            for c in range(r + 1, n):
                s -= m[r, c] * z[c, rhs]
            z[r, rhs] = s / m[r, r]


@numba.njit(cache=True, error_model="numpy")
def _quad(u, dk, y):
    s = 0.0
    for j in range(9):
        d = 0.0
        for r in range(6):
            d += u[j, r] * y[r]
        s += dk[j] * d * d
    return s


@numba.njit(cache=True, error_model="numpy")
def _share(p_h, mp, y, quad):
    """Share of platform horizontal translation in the kinetic energy of platform vector y,
    given ``quad = sum dk (u . y)^2`` (minus the legs' kinetic energy)."""
    hx = 0.0
    hy = 0.0
    for r in range(6):
        hx += p_h[0, r] * y[r]
        hy += p_h[1, r] * y[r]
    return mp * (hx * hx + hy * hy) / (1.0 - quad)


@numba.njit(cache=True, error_model="numpy")
def _solve_draw(u, p_h, mp, legs, kh_g, kv_g, c_g, out, w):
    k, dk, vals, y, lam, share, rvals, a, vecs, ys, z, new_ys, m, rr, rv, cand = w
    # the whole assembly on the legs' series compliances (1/kh_p + 1/kh_g + L^2/C_g): an
    # estimate of the horizontal eigenvalue at which to condense first
    ktot = 0.0
    mtot = mp
    for i in range(3):
        h2 = 4.0 * legs[i, 4] * legs[i, 4]
        ktot += 1.0 / (1.0 / legs[i, 0] + 1.0 / kh_g[i] + h2 / c_g[i])
        mtot += legs[i, 2]
    _coefficients(ktot / mtot, legs, kh_g, kv_g, c_g, k, dk)
    _assemble(u, k, a)
    # a few sweeps suffice: the refinement below polishes the candidates
    _jacobi(a, vals, vecs, 6, 3)
    for j in range(6):
        for r in range(6):
            y[r] = vecs[r, j]
        share[j] = _share(p_h, mp, y, _quad(u, dk, y))
    # candidates: modes by decreasing share; beyond the first two, those within 0.2 of the
    # second (the shares at the estimated eigenvalue are approximate), at most four
    for j in range(6):
        cand[j] = j
    for j in range(6):
        for t in range(j + 1, 6):
            if share[cand[t]] > share[cand[j]]:
                tmp = cand[j]
                cand[j] = cand[t]
                cand[t] = tmp
    nk = 2
    while nk < 4 and share[cand[1]] - share[cand[nk]] < 0.2:
        nk += 1
    for s in range(nk):
        lam[s] = vals[cand[s]]
        for r in range(6):
            ys[r, s] = vecs[r, cand[s]]
    # keep the candidates sorted by eigenvalue: the s-th Ritz value belongs to candidate s
    for s in range(nk):
        for t in range(s + 1, nk):
            if lam[t] < lam[s]:
                tmp = lam[s]
                lam[s] = lam[t]
                lam[t] = tmp
                for r in range(6):
                    tmp = ys[r, s]
                    ys[r, s] = ys[r, t]
                    ys[r, t] = tmp
    for _it in range(30):
        change = 0.0
        for s in range(nk):
            _coefficients(lam[s], legs, kh_g, kv_g, c_g, k, dk)
            _assemble(u, k, a)
            _solve_k(a, lam[s] * (1.0 - 1e-9), ys, z, m, nk)
            # modified Gram-Schmidt
            for c in range(nk):
                for p in range(c):
                    d = 0.0
                    for r in range(6):
                        d += z[r, p] * z[r, c]
                    for r in range(6):
                        z[r, c] -= d * z[r, p]
                nrm = 0.0
                for r in range(6):
                    nrm += z[r, c] * z[r, c]
                nrm = math.sqrt(nrm)
                for r in range(6):
                    z[r, c] /= nrm
            # Rayleigh-Ritz in the candidates' subspace
            for p in range(nk):
                for q in range(p, nk):
                    acc = 0.0
                    for r in range(6):
                        az = 0.0
                        for c in range(6):
                            az += a[r, c] * z[c, q]
                        acc += z[r, p] * az
                    rr[p, q] = acc
                    rr[q, p] = acc
            _jacobi(rr, rvals, rv, nk, 50)
            # the Ritz vector that continues this candidate: largest overlap with its vector
            for p in range(nk):
                acc = 0.0
                for r in range(6):
                    acc += z[r, p] * ys[r, s]
                y[p] = acc  # coefficients of ys[:, s] in the orthonormal basis z
            pick = 0
            best_overlap = -1.0
            for p in range(nk):
                acc = 0.0
                for q in range(nk):
                    acc += rv[q, p] * y[q]
                if abs(acc) > best_overlap:
                    best_overlap = abs(acc)
                    pick = p
            mu = rvals[pick]
            for r in range(6):
                acc = 0.0
                for p in range(nk):
                    acc += z[r, p] * rv[p, pick]
                y[r] = acc
                new_ys[r, s] = acc
            quad = _quad(u, dk, y)
            step = (mu - lam[s]) / (1.0 - quad)
            lam[s] += step
            change = max(change, abs(step) / abs(lam[s]))
            share[s] = _share(p_h, mp, y, quad)
        for r in range(6):
            for s in range(nk):
                ys[r, s] = new_ys[r, s]
        if change < 1e-7:  # Newton is quadratic: the remaining error is ~change^2
            break
    # the two candidates with the largest exact share, lower frequency first
    lo = 0
    for s in range(nk):
        if share[s] > share[lo]:
            lo = s
    hi = 0 if lo != 0 else 1
    for s in range(nk):
        if s != lo and share[s] > share[hi]:
            hi = s
    if lam[hi] < lam[lo]:
        tmp = lo
        lo = hi
        hi = tmp
    out[0] = math.sqrt(max(lam[lo], 0.0)) / (2.0 * math.pi)
    out[1] = math.sqrt(max(lam[hi], 0.0)) / (2.0 * math.pi)
    # two candidates that converged onto the same mode (a cluster of three nearly equal
    # modes): flag the draw, the caller solves it with the full 21-DOF solver
    dot = 0.0
    n_lo = 0.0
    n_hi = 0.0
    for r in range(6):
        dot += ys[r, lo] * ys[r, hi]
        n_lo += ys[r, lo] * ys[r, lo]
        n_hi += ys[r, hi] * ys[r, hi]
    if not abs(dot) < 0.5 * math.sqrt(n_lo * n_hi):
        out[0] = math.nan
        out[1] = math.nan
    # azimuth of the platform's horizontal translation, folded to [0, 180) degrees
    for slot, col in ((2, lo), (3, hi)):
        hx = 0.0
        hy = 0.0
        for r in range(6):
            hx += p_h[0, r] * ys[r, col]
            hy += p_h[1, r] * ys[r, col]
        if hx < 0.0 or (hx == 0.0 and hy < 0.0):
            hx = -hx
            hy = -hy
        az = math.degrees(math.atan2(hy, hx))
        if abs(az) < 1e-9:
            az = 0.0
        out[slot] = az % 180.0


@numba.njit(cache=True, parallel=True, error_model="numpy")
def _kernel(u, p_h, mp, legs, kh_g, kv_g, c_g, out, blocks):
    n = kh_g.shape[0]
    for b in numba.prange(blocks):
        # contiguous work arrays, allocated once per block of draws
        w = (
            np.zeros(9),
            np.zeros(9),
            np.zeros(6),
            np.zeros(6),
            np.zeros(4),
            np.zeros(6),
            np.zeros(4),
            np.zeros((6, 6)),
            np.zeros((6, 6)),
            np.zeros((6, 4)),
            np.zeros((6, 4)),
            np.zeros((6, 4)),
            np.zeros((6, 10)),
            np.zeros((4, 4)),
            np.zeros((4, 4)),
            np.zeros(6, dtype=np.int64),
        )
        for j in range(b * n // blocks, (b + 1) * n // blocks):
            _solve_draw(u, p_h, mp, legs, kh_g[j], kv_g[j], c_g[j], out[j], w)


def _per_foot(name: str, values: ArrayLike, n: int | None) -> NDArray[np.float64]:
    arr = np.asarray(values, dtype=float)
    if arr.ndim == 1:
        arr = np.repeat(arr[:, None], 3, axis=1)
    elif arr.ndim == 0:
        arr = np.full((1 if n is None else n, 3), float(arr))
    if arr.ndim != 2 or arr.shape[1] != 3 or (n is not None and arr.shape[0] != n):
        raise ConfigError(name, arr.shape, f"(N,) or (N, 3) with N = {n}")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        bad = arr[~(np.isfinite(arr) & (arr > 0))].ravel()[0]
        raise ConfigError(name, float(bad), "finite and > 0")
    return np.ascontiguousarray(arr)


def horizontal_frequencies(
    geometry: ForwardGeometry | LVLConfig,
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
        ``eigenmodes(config).horizontal_frequencies_hz``.  The rare draws the compiled
        solver cannot settle (about one in a million) are solved by the 21-DOF solver.

    Raises
    ------
    ConfigError
        For non-positive, non-finite or mis-shaped parameters.
    """
    return horizontal_modes(geometry, kh_g, c_g, kv_g).freq_hz


@dataclass(frozen=True)
class HorizontalModes:
    """The two horizontal platform modes of N parameter sets.

    Attributes
    ----------
    freq_hz
        (N, 2) lower and upper frequency [Hz].
    direction_deg
        (N, 2) azimuth of their platform translation from +X, in [0, 180) degrees, as
        :attr:`seislvl.modes.Modes.direction_deg`.
    n_fallback
        Draws the compiled solver flagged (two candidates converged onto one mode of a
        cluster of nearly equal modes) and the 21-DOF solver solved instead.
    """

    freq_hz: NDArray[np.float64]
    direction_deg: NDArray[np.float64]
    n_fallback: int = 0


def horizontal_modes(
    geometry: ForwardGeometry | LVLConfig, kh_g: ArrayLike, c_g: ArrayLike, kv_g: ArrayLike
) -> HorizontalModes:
    """Frequencies and directions of the two horizontal modes (see
    :func:`horizontal_frequencies` for the parameters)."""
    geo = forward_geometry(geometry) if isinstance(geometry, LVLConfig) else geometry
    kh = _per_foot("kh_g", kh_g, None)
    n = kh.shape[0]
    cg = _per_foot("c_g", c_g, n)
    kv = _per_foot("kv_g", kv_g, n)
    out = np.empty((n, 4))
    blocks = max(1, min(n, 8 * numba.get_num_threads()))
    _kernel(geo.u, geo.p_h, geo.platform_mass_kg, geo.legs, kh, kv, cg, out, blocks)
    failed = np.flatnonzero(~np.all(np.isfinite(out), axis=1))
    for j in failed:  # about one draw in a million: solve it exactly, the slow way
        from dataclasses import replace

        from seislvl.modes import eigenmodes

        m = eigenmodes(replace(geo.config, kh_g=tuple(kh[j]), c_g=tuple(cg[j]), kv_g=tuple(kv[j])))
        pair = list(m.horizontal_pair())
        out[j, :2] = m.frequencies_hz[pair]
        out[j, 2:] = m.direction_deg[pair]
    return HorizontalModes(out[:, :2].copy(), out[:, 2:].copy(), int(failed.size))
