"""The LVL on a physical ground: the equations of motion with each foot's complex,
frequency-dependent impedance in place of the fitted springs and Q (Sect. 4.1, Eq. 14, with
:mod:`seislvl.ground.foundation`).

At every frequency

    ``(K_s (1 + i/Q_s) + K_g(omega) - omega^2 M) q = F(omega) d``,

where ``K_s`` are the platform-leg springs with the legs' structural loss ``1/Q_s``
(:attr:`~seislvl.ground.site.PhysicalGround.structure_q`), and the ground part is that of the
spring model (:func:`seislvl.model.matrices.ground_stiffness_basis`) with each foot's
``kv_g``, ``kh_g`` and ``C_g`` replaced by its vertical, horizontal and rocking impedance
``K(omega) = K_static (k(a0) + i a0 c(a0))``; ``F(omega)`` is the forcing of the feet by the
ground displacement ``d`` through the same impedances.  The foot's torsion does not enter:
the legs of the model do not turn about the vertical (Sect. 4.1).  The ground's loss is then
its radiation and its material damping; the paper's fitted ``Q`` has no part in it.

The system is solved directly at each frequency, on the free coordinates of the rigid
structural links (:func:`seislvl.model.reduction.constrained_reduction`).  With the dashpots
and the material damping set to zero it is the spring model with ``kh_g``, ``kv_g`` and
``C_g`` at the feet's static values and ``q = inf`` (:func:`spring_config`; tested).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from seislvl.errors import ConfigError, SolverError
from seislvl.ground.foundation import foot_impedance
from seislvl.ground.impedance import rocking_cone_delay_s
from seislvl.ground.site import PhysicalGround
from seislvl.model import (
    LVLConfig,
    constrained_reduction,
    constraint_matrix,
    mass_matrix,
)
from seislvl.model.matrices import (
    constraint_ground_input,
    foot_operator,
    ground_stiffness_basis,
    link_rows,
    structural_stiffness,
)

__all__ = [
    "GroundSystem",
    "feet_impedances",
    "ground_system",
    "physical_values",
    "spring_config",
]

#: Rows of a foot's impedance array used by the model, in the order of the spring model's
#: ground parameters (kv_g, kh_g, c_g): vertical, horizontal, rocking.
_USED = (1, 0, 2)


def feet_impedances(
    ground: PhysicalGround, freq_hz: NDArray[np.float64]
) -> tuple[NDArray[np.complex128], NDArray[np.complex128], tuple[str, ...], NDArray[np.bool_]]:
    """The impedances the model uses, per foot: ``(total, elastic, flags, valid)``.

    ``total`` and ``elastic`` are (3 feet, 3 [kv, kh, c], n_freq), with and without the
    material damping; ``flags`` joins the feet's flags (each once, foot numbers named where
    the feet differ); ``valid`` (n_freq,) is where every foot's formulas hold.
    """
    total = np.empty((3, 3, freq_hz.size), dtype=complex)
    elastic = np.empty_like(total)
    flags: list[str] = []
    valid = np.ones(freq_hz.size, dtype=bool)
    seen: dict[tuple, Any] = {}
    for i in range(3):
        key = (ground.material(i), ground.foot(i), ground.layer_depth_m[i])
        if key not in seen:  # identical feet are computed once
            seen[key] = foot_impedance(key[0], key[1], freq_hz, layer_depth_m=key[2])
        z = seen[key]
        total[i], elastic[i] = z.impedance[list(_USED)], z.radiation[list(_USED)]
        valid &= z.valid if z.valid is not None else ~z.outside_validity
        for flag in z.flags:
            text = f"foot {i + 1}: {flag}" if ground.feet_differ else flag
            if text not in flags:
                flags.append(text)
    return total, elastic, tuple(flags), valid


def spring_config(config: LVLConfig, ground: PhysicalGround) -> LVLConfig:
    """``config`` with each foot's static impedances as its springs (``kv_g``, ``kh_g``,
    ``c_g``) and no fitted loss (``q = inf``): the spring model the physical ground reduces
    to at 0 Hz."""
    z, _, _, _ = feet_impedances(ground, np.zeros(1))
    k = z[:, :, 0].real
    try:
        return dataclasses.replace(
            config, kv_g=tuple(k[:, 0]), kh_g=tuple(k[:, 1]), c_g=tuple(k[:, 2]), q=math.inf
        )
    except ConfigError as exc:  # a foot too stiff for the model: name the ground
        raise ConfigError(
            "ground", ground.describe(), f"feet whose static springs the model takes "
            f"({exc.field} would be {exc.value}: {exc.allowed})",
        ) from None  # fmt: skip


@dataclass(frozen=True)
class GroundSystem:
    """The matrices of the LVL on a physical ground, on the free coordinates ``z``
    (``q = N z + P d``).

    Attributes
    ----------
    config
        :func:`spring_config` of the configuration.
    basis, particular
        ``N`` (21, r) and ``P`` (21, n_in) of the rigid structural links.
    m, ks
        ``N^T M N`` and ``N^T K_s (1 + i/Q_s) N``, (r, r).
    kg
        (3 feet, 3 [kv, kh, c], r, r): unit ground matrices on the free coordinates.
    fg
        (3 feet, 3 [kv, kh, c], r, n_in): unit ground forcings, less ``K P``.
    m_p
        ``N^T M P`` (r, n_in).
    ks_p
        ``-N^T K_s (1 + i/Q_s) P`` (r, n_in).
    ug
        (3, 3, r, 2): the link rows of each unit ground matrix, ``kg = ug ug^T`` (the
        vertical's second column is zero).
    relaxation_s
        (9,) per foot and impedance, the delay ``tau`` of a term ``beta / (1 + s tau)`` the
        impedance may hold (the rocking cone's ``z0/c``, :func:`~seislvl.ground.impedance.
        rocking_cone_delay_s`), 0 where none; used by the modal solve only.
    """

    config: LVLConfig
    basis: NDArray[np.float64]
    particular: NDArray[np.float64]
    m: NDArray[np.float64]
    ks: NDArray[np.complex128]
    kg: NDArray[np.float64]
    fg: NDArray[np.float64]
    m_p: NDArray[np.float64]
    ks_p: NDArray[np.complex128]
    ug: NDArray[np.float64]
    relaxation_s: tuple[float, ...] = (0.0,) * 9

    def feet(self, z: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """The impedances ``z`` (3, 3, n_freq) under each of the LVL's feet: ``z`` itself."""
        return z

    def stiffness(self, z: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """``K(omega)`` on the free coordinates for impedances ``z`` (3, 3, n_freq):
        (n_freq, r, r)."""
        r = self.m.shape[0]
        k = z.reshape(9, -1).T @ self.kg.reshape(9, r * r)  # one product over the frequencies
        k += self.ks.reshape(1, -1)  # in place: a fresh array costs more than the product
        return k.reshape(-1, r, r)

    def forcing(self, z: NDArray[np.complex128], omega2: NDArray[np.float64]) -> NDArray:
        """The right-hand side per unit ground input, (n_freq, r, n_in)."""
        r, n_in = self.fg.shape[2:]
        rhs = (z.reshape(9, -1).T @ self.fg.reshape(9, r * n_in)).reshape(-1, r, n_in)
        rhs += self.ks_p[None]
        rhs += omega2[:, None, None] * self.m_p[None]
        return rhs


def ground_system(config: LVLConfig, ground: PhysicalGround, inputs: str) -> GroundSystem:
    """Assemble :class:`GroundSystem` for ``inputs`` ``"rigid"`` (ground x, y, z under all
    feet) or ``"feet"`` (each foot's x, y, z); cached (the matrices are read-only)."""
    return _ground_system(config, ground, inputs)


@functools.lru_cache(maxsize=64)
def _ground_system(config: LVLConfig, ground: PhysicalGround, inputs: str) -> GroundSystem:
    springs = spring_config(config, ground)
    loss = 1.0 + (0.0 if ground.structure_q == math.inf else 1.0 / ground.structure_q) * 1j
    c = constraint_matrix(springs)
    g = constraint_ground_input(springs)
    basis9 = ground_stiffness_basis(springs)  # (3, 3 [kv, kh, c], 21, 21)
    feet = foot_operator(springs)  # (3, 3 [x, y, z], 21)
    forcing = np.zeros((3, 3, 21, 9))
    for i in range(3):
        forcing[i, 0, :, 3 * i + 2] = feet[i, 2]
        forcing[i, 1, :, 3 * i : 3 * i + 2] = feet[i, :2].T
    if inputs == "rigid":
        sum_feet = np.tile(np.eye(3), (3, 1))
        forcing, g = forcing @ sum_feet, g @ sum_feet
    free = constrained_reduction(c, g)
    n, p = free.basis, free.particular
    m = mass_matrix(springs)
    ks = structural_stiffness(springs) * loss
    kg = np.einsum("ia,pfab,bj->pfij", n.T, basis9, n, optimize=True)
    links = link_rows(springs).reshape(3, 10, 21)
    rows = np.zeros((3, 3, 2, 21))  # per foot: kv (foot z), kh (foot x, y), c (leg tilts)
    rows[:, 0, 0], rows[:, 1], rows[:, 2] = links[:, 5], links[:, 3:5], links[:, 8:10]
    fg = np.einsum("ia,pfab->pfib", n.T, forcing - basis9 @ p, optimize=True)
    system = GroundSystem(
        springs,
        n,
        p,
        n.T @ m @ n,
        n.T @ ks @ n,
        kg,
        fg,
        n.T @ m @ p,
        -(n.T @ ks @ p),
        np.einsum("ia,fpca->fpic", n.T, rows),
        tuple(
            rocking_cone_delay_s(ground.material(i), ground.radius_m[i]) if p == 2 else 0.0
            for i in range(3)
            for p in range(3)
        ),
    )
    for field in dataclasses.fields(system)[1:-1]:  # contiguous (reshaped per call), frozen
        array = np.ascontiguousarray(getattr(system, field.name))
        array.flags.writeable = False
        object.__setattr__(system, field.name, array)
    return system


def physical_values(
    config: LVLConfig,
    ground: PhysicalGround,
    freq_hz: NDArray[np.float64],
    *,
    inputs: str,
    outputs: NDArray[np.float64],
    impedances: NDArray[np.complex128] | None = None,
    method: str = "modal",
) -> NDArray[np.complex128]:
    """The response ``outputs @ q`` per unit ground input, (n_out, n_in, n_freq).

    Parameters
    ----------
    config, ground
        The LVL and the physical ground.
    freq_hz
        (n_freq,) frequencies [Hz], checked by the caller.
    inputs
        ``"rigid"`` or ``"feet"``.
    outputs
        (n_out, 21) output operator.
    impedances
        (3, 3, n_freq) impedances to use instead of the ground's (the tests set the dashpots
        to zero with them); default :func:`feet_impedances`.
    method : {"modal", "direct"}, default "modal"
        ``"direct"``: one complex solve per frequency.  ``"modal"``: each impedance is split
        into a least-squares part ``a + i omega c - omega^2 m`` (spring, dashpot, added
        mass; exact for the cone models of a disk on a half-space) and a remainder; the
        first is solved once by the complex modes of its state-space form, the remainder
        (rocking's frequency dependence, a layer's cut-off) by the Woodbury identity, a
        small solve per frequency (more than :data:`_WOODBURY_MAX` link rows of remainder:
        the direct solve, which is then faster).  Exact in exact arithmetic; the modal result
        is checked
        against direct solves at 8 frequencies and replaced by them where it differs by
        more than 1e-9 (relative to the largest response).

    Raises
    ------
    SolverError
        If the system is singular at a frequency (a loss-free resonance exactly on the grid).
    """
    system = ground_system(config, ground, inputs)
    z = feet_impedances(ground, freq_hz)[0] if impedances is None else impedances
    omega2 = (2 * np.pi * freq_hz) ** 2
    out = outputs @ system.basis
    static = (outputs @ system.particular)[:, :, None]
    if method == "modal" and freq_hz.size > _PROBES:
        probe = np.unique(np.linspace(0, freq_hz.size - 1, _PROBES).astype(int))
        ref = _direct(system, z[:, :, probe], omega2[probe], out)
        try:
            fast = _modal(system, z, freq_hz, out)  # None where the direct solve is faster
        except (np.linalg.LinAlgError, FloatingPointError, ValueError):
            fast = None
        scale = max(float(np.abs(ref).max()), 1e-300)
        if fast is not None and np.abs(fast[:, :, probe] - ref).max() <= _TOL * scale:
            return fast + static
    return _direct(system, z, omega2, out) + static


#: Most link rows the Woodbury step takes; beyond (a layer's cut-off on every foot) the
#: direct solve is faster (measured in benchmarks/bench_ground.py).
_WOODBURY_MAX = 6
#: Relative remainder of an impedance's fit below which the fit is taken as exact (the
#: certificate below checks the whole result).
_FIT_TOL = 1e-11
#: Most frequencies the impedances' least-squares fit uses.
_FIT_POINTS = 64
#: Frequencies per block of the modal sums (small temporaries stay in cache: several times
#: faster than one pass over 2,000 frequencies, measured).
_MODAL_BLOCK = 500
#: Frequencies of the direct solves that certify a modal result, and the agreement needed.
_PROBES = 8
_TOL = 1e-9


def _direct(
    system: GroundSystem, z: NDArray[np.complex128], omega2: NDArray[np.float64], out: NDArray
) -> NDArray[np.complex128]:
    """One complex solve per frequency, in blocks of :data:`_BLOCK` frequencies (small
    temporaries are reused by the allocator; large fresh ones cost page faults)."""
    n_in = system.fg.shape[-1]
    result = np.empty((out.shape[0], n_in, omega2.size), dtype=complex)
    for lo in range(0, omega2.size, _BLOCK):
        part = slice(lo, lo + _BLOCK)
        a = system.stiffness(z[:, :, part])
        a -= omega2[part, None, None] * system.m[None]
        try:
            sol = np.linalg.solve(a, system.forcing(z[:, :, part], omega2[part]))
        except np.linalg.LinAlgError:
            raise SolverError(
                "physical ground: K(omega) - omega^2 M is singular at a frequency of the grid "
                "(a resonance without loss exactly on it; give xi or structure_q > 0 loss)"
            ) from None
        result[:, :, part] = np.einsum("or,fri->oif", out, sol)
    return result


#: Frequencies per block of the direct solve.
_BLOCK = 16


def _linear_fit(
    z: NDArray[np.complex128], w: NDArray[np.float64], tau: NDArray[np.float64]
) -> tuple[NDArray[np.complex128], NDArray[np.float64], NDArray[np.float64], NDArray]:
    """Per impedance (9, n_freq): the least-squares
    ``a + s c + s^2 m + beta[0] / (1 + s tau) + beta[1] / (1 - s tau)`` (``s = i w``; ``a``
    and ``beta`` complex, ``c, m >= 0``; ``beta`` only where ``tau > 0``).  The mirror pole
    ``beta[1]`` is tried only where the first leaves a remainder: a frequency-independent
    loss on a cone's spring, whose real part holds ``b^2 / (1 + b^2)``, needs it."""
    zz = z.reshape(9, -1)
    s = 1j * w
    # the coefficients from at most _FIT_POINTS frequencies spread over the grid; whether
    # the fit is exact is judged on every frequency
    sub = np.unique(np.linspace(0, w.size - 1, min(w.size, _FIT_POINTS)).astype(int))
    out_a = np.empty(9, dtype=complex)
    out_c, out_m = np.zeros(9), np.zeros(9)
    out_b = np.zeros((9, 2), dtype=complex)
    for t in np.unique(tau):  # one least-squares solve per basis, every impedance it fits
        todo = np.flatnonzero(tau == t)
        for poles in (0, 1, 2) if t > 0 else (0,):
            if poles == 0 and t > 0:
                continue
            cols = [np.ones_like(s), 1j * np.ones_like(s), s, s**2]
            for pole in (1 / (1 + s * t), 1 / (1 - s * t))[:poles]:
                cols.extend((pole, 1j * pole))
            basis = np.stack(cols, axis=1)
            b_sub, z_sub = basis[sub], zz[todo][:, sub]
            rhs = np.vstack([z_sub.real.T, z_sub.imag.T])
            x = np.linalg.lstsq(np.vstack([b_sub.real, b_sub.imag]), rhs, rcond=None)[0]
            out_a[todo] = x[0] + 1j * x[1]
            out_c[todo], out_m[todo] = np.maximum(x[2], 0.0), np.maximum(x[3], 0.0)
            for e in range(poles):
                out_b[todo, e] = x[4 + 2 * e] + 1j * x[5 + 2 * e]
            fit = basis @ x  # (n_freq, n_todo)
            miss = np.abs(zz[todo].T - fit).max(axis=0) > _FIT_TOL * np.abs(zz[todo]).max(axis=1)
            todo = todo[miss]
            if todo.size == 0:
                break
    return out_a, out_c, out_m, out_b


def _modal(
    system: GroundSystem,
    z: NDArray[np.complex128],
    freq_hz: NDArray[np.float64],
    out: NDArray,
    woodbury_max: int = _WOODBURY_MAX,
) -> NDArray[np.complex128] | None:
    """The modal solve of :func:`physical_values` (``None`` where the remainder would need
    more than ``woodbury_max`` link rows): ``R(s) = (K_a + s C + s^2 M')^-1`` by the
    complex modes ``mu`` of its companion form, ``R = Phi diag(1 / (s - mu)) Psi``; each sum
    over the modes is one matrix product over all frequencies (``s^n / (s - mu)`` split
    into partial fractions), and the remainder of the impedances is added by the Woodbury
    identity."""
    w = 2 * np.pi * freq_hz
    s = 1j * w
    tau = np.asarray(system.relaxation_s, dtype=float)
    a, c, m, beta = _linear_fit(z, w, tau)
    r = system.m.shape[0]
    kg = system.kg.reshape(9, r, r)
    mass = system.m + np.tensordot(m, kg, 1)
    m_inv = np.linalg.inv(mass)
    k_a = system.ks + np.tensordot(a, kg, 1)
    # a term beta / (1 +- s tau) on a link row u is an internal state
    # xi = u^T q / (1 +- s tau) (+-tau xi' = u^T q - xi) whose force on the structure is beta u xi
    ug = system.ug.reshape(9, r, 2)
    relax = [(p, k, e) for p in range(9) for e in range(2) if beta[p, e] != 0
             for k in range(2) if np.any(ug[p, :, k])]  # fmt: skip
    n_x = len(relax)
    u_x = np.zeros((r, n_x))
    b_x, rate = np.zeros(n_x, dtype=complex), np.zeros(n_x)
    for col, (p, k, e) in enumerate(relax):
        u_x[:, col], b_x[col], rate[col] = ug[p, :, k], beta[p, e], (1 - 2 * e) / tau[p]
    comp = np.block([
        [np.zeros((r, r)), np.eye(r), np.zeros((r, n_x))],
        [-m_inv @ k_a, -m_inv @ np.tensordot(c, kg, 1), -(m_inv @ u_x) * b_x],
        [u_x.T * rate[:, None], np.zeros((n_x, r)), -np.diag(rate)],
    ])  # fmt: skip
    mu, v = np.linalg.eig(comp)
    phi, psi = v[:r], np.linalg.inv(v)[:, r : 2 * r] @ m_inv  # (r, n), (n, r)
    zz = z.reshape(9, -1)
    fitted = a[:, None] + s[None] * c[:, None] + (s**2)[None] * m[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        for e, sign in enumerate((1, -1)):
            fitted = fitted + np.where(
                tau[:, None] > 0, beta[:, e, None] / (1 + sign * s[None] * tau[:, None]), 0
            )
    delta = zz - fitted
    scale = np.maximum(np.abs(zz).max(axis=1), 1e-300)
    rest = np.flatnonzero(np.abs(delta).max(axis=1) > _FIT_TOL * scale)
    if np.count_nonzero(system.ug.reshape(9, r, 2)[rest].any(axis=1)) > woodbury_max:
        return None  # a large remainder (a layer's cut-off): the direct solve is faster
    forces = system.fg.reshape(9, r, -1)  # (9, r, n_in)
    f0 = np.tensordot(a, forces, 1) + system.ks_p
    f1 = np.tensordot(c, forces, 1)
    f2 = np.tensordot(m, forces, 1) - system.m_p  # omega^2 m_p = -s^2 m_p
    p0, p1, p2 = psi @ f0, psi @ f1, psi @ f2
    # s g = 1 + mu g and s^2 g = s + mu + mu^2 g: R rhs = Phi (g B + C0) + s Phi P2
    b = p0 + mu[:, None] * p1 + (mu**2)[:, None] * p2
    c0, c1 = phi @ (p1 + mu[:, None] * p2), phi @ p2

    phi_o = out @ phi
    n_in = system.fg.shape[-1]
    if rest.size:
        u = system.ug.reshape(9, r, 2)[rest].transpose(1, 0, 2).reshape(r, -1)  # (r, n_w)
        d_all = np.repeat(delta[rest], 2, axis=0).T  # (n_freq, n_w)
        phi_u, w_u = u.T @ phi, psi @ u
        forced = [(jj, psi @ forces[jj]) for jj in rest if np.any(forces[jj])]
    y = np.empty((out.shape[0], n_in, w.size), dtype=complex)
    for lo in range(0, w.size, _MODAL_BLOCK):  # blocks of frequencies: small temporaries
        part = slice(lo, lo + _MODAL_BLOCK)
        sb = s[part]
        g = 1.0 / (sb[:, None] - mu[None, :])  # (n_block, n)

        def modal(left: NDArray, right: NDArray, g: NDArray = g) -> NDArray:
            """``sum_k g_k left[:, k] right[k]`` per frequency: (n_block, n_left, n_right)."""
            prod = (left.T[:, :, None] * right[:, None, :]).reshape(mu.size, -1)
            return (g @ prod).reshape(g.shape[0], left.shape[0], right.shape[1])

        def lin(left_phi: NDArray, left: NDArray, sb: NDArray = sb) -> NDArray:
            """``left R(s) rhs_lin`` per frequency."""
            return modal(left_phi, b) + (left @ c0)[None] + sb[:, None, None] * (left @ c1)[None]

        yb = lin(phi_o, out)
        if rest.size:
            d = d_all[part]
            ub = lin(phi_u, u.T)  # U^T R rhs_lin
            for jj, pf in forced:
                yb = yb + delta[jj, part][:, None, None] * modal(phi_o, pf)
                ub = ub + delta[jj, part][:, None, None] * modal(phi_u, pf)
            t = np.eye(u.shape[1])[None] + d[:, :, None] * modal(phi_u, w_u)
            y_w = np.linalg.solve(t, d[:, :, None] * ub)  # (n_block, n_w, n_in)
            o_w = modal(phi_o, w_u)  # (n_block, n_out, n_w)
            for k in range(u.shape[1]):  # a sum of n_w broadcasts beats a batched product
                yb = yb - o_w[:, :, k, None] * y_w[:, None, k, :]
        y[:, :, part] = yb.transpose(1, 2, 0)
    return y
