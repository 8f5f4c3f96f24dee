"""The pair's Q of the batched forward model against the complex eigenvalues of the 21-DOF model.

Run: ``python benchmarks/bench_link_loss.py [--draws N]``.  For three losses on Fig. 13's
geometry (log-uniform kh_g 1e4-1e7 N/m, C_g 1e2-1e6 N m/rad, kv_g 1e5-1e8 N/m):

* per-foot grounds, a Q of 10-100 per link kind and foot and a structural Q of 30-300;
* per-foot grounds, one ground Q of 33 (the paper's loss, Fig. 13's Q);
* feet alike, a Q of 5-200 per link kind and foot and a structural Q of 5-200 (the loss
  breaks the symmetry of a nearly degenerate pair: the two Q are compared as a set);

each draw's Q from ``horizontal_modes(..., loss=...)`` (the modal strain energy method)
against ``Re / Im`` of the eigenvalues of ``B^T diag(w (1 + i eta)) B`` and the mass matrix
(``scipy.linalg.eig``), each damped mode matched by its mass-weighted overlap with the
undamped one.  Prints the median and largest relative error, the draws flagged
(``q_coupled``), the largest error of an unflagged draw, and the error against the estimate
``q_coupling`` (and against the bare estimate, without ``Q_SAFETY``).
"""

from __future__ import annotations

import argparse
import math
from dataclasses import replace

import numpy as np
import scipy.linalg

from seislvl.ground import LinkLoss, horizontal_modes
from seislvl.ground.link_loss import Q_SAFETY
from seislvl.model import eigenmodes, get_preset, mass_matrix
from seislvl.model.matrices import link_rows, link_stiffness


def complex_quality_factors(config, q_kh, q_c, q_kv, q_s) -> np.ndarray:
    """Q of the lower and the upper damped mode of ``config`` with every link's stiffness
    times ``1 + i / Q`` (per foot ``q_kh``, ``q_c``, ``q_kv``; ``q_s`` the platform-leg
    springs'): the eigenvalues whose vectors overlap most with the undamped pair's."""
    w = link_stiffness(config)
    eta = np.zeros((3, 10))
    eta[:, :3] = 1 / q_s
    eta[:, 3:5] = 1 / np.asarray(q_kh)[:, None]
    eta[:, 5] = 1 / np.asarray(q_kv)
    eta[:, 8:] = 1 / np.asarray(q_c)[:, None]
    b = link_rows(config)
    k = (b.T * (np.where(np.isfinite(w), w, 0.0) * (1 + 1j * eta.ravel()))) @ b
    m = mass_matrix(config)
    lam, vec = scipy.linalg.eig(k, m)
    modes = eigenmodes(config)
    phi = modes.shapes[:, list(modes.horizontal_resonances().indices)]
    norm = np.sqrt(np.abs(np.einsum("ik,ij,jk->k", vec.conj(), m, vec)))
    mu = lam[np.argmax(np.abs(phi.T @ m @ vec) / norm, axis=1)]
    return mu.real / mu.imag


def _case(config, n: int, seed: int, kind: str) -> str:
    rng = np.random.default_rng(seed)
    kh, cg, kv = (10 ** rng.uniform(lo, hi, (n, 3)) for lo, hi in ((4, 7), (2, 6), (5, 8)))
    as_set = kind == "feet alike, a Q per foot"
    if as_set:
        kh, cg, kv = (np.repeat(x[:, :1], 3, axis=1) for x in (kh, cg, kv))
        q_kh, q_c, q_kv = (rng.uniform(5, 200, (n, 3)) for _ in range(3))
        q_s = rng.uniform(5, 200, n)
    elif kind == "one ground Q of 33":
        q_kh = q_c = q_kv = np.full((n, 3), 33.0)
        q_s = np.full(n, math.inf)
    else:
        q_kh, q_c, q_kv = (rng.uniform(10, 100, (n, 3)) for _ in range(3))
        q_s = rng.uniform(30, 300, n)
    r = horizontal_modes(config, kh_g=kh, c_g=cg, kv_g=kv, loss=LinkLoss(q_kh, q_c, q_kv, q_s))
    err = np.empty((n, 2))
    for j in range(n):
        draw = replace(config, kh_g=tuple(kh[j]), c_g=tuple(cg[j]), kv_g=tuple(kv[j]))
        q_ref = complex_quality_factors(draw, q_kh[j], q_c[j], q_kv[j], q_s[j])
        q = r.quality_factor[j]
        err[j] = np.abs(np.sort(q) / np.sort(q_ref) - 1) if as_set else np.abs(q / q_ref - 1)
    worst = err.max(axis=1)
    flagged = r.q_coupled
    ratio = worst / r.q_coupling
    unflagged = f"{worst[~flagged].max():9.1e}" if (~flagged).any() else f"{'-':>9s}"
    return (
        f"{kind:28s} {np.median(err):8.1e} {worst.max():8.1e} {int(flagged.sum()):5d}/{n:<4d}"
        f" {unflagged} {ratio.max():9.2f} {Q_SAFETY * ratio.max():9.2f} {int(np.sum(ratio > 1)):5d}"
    )


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--draws", type=int, default=300, help="draws per loss")
    p.add_argument("--seed", type=int, default=1, help="seed of the draws (default 1)")
    args = p.parse_args()
    config = get_preset("fig13").config
    print(f"relative error of Q against the complex eigenvalues, {args.draws} draws per loss")
    print(
        f"{'loss':28s} {'median':>8s} {'largest':>8s} {'flagged':>10s} {'unflagged':>9s}"
        f" {'err/est':>9s} {'err/bare':>9s} {'above':>5s}"
    )
    for kind in ("a Q per link and foot", "one ground Q of 33", "feet alike, a Q per foot"):
        print(_case(config, args.draws, args.seed, kind))
    print(
        "(unflagged: the largest error of a draw not flagged; err/est: the largest error over "
        "q_coupling; err/bare: over the estimate without Q_SAFETY; above: errors above "
        "q_coupling)"
    )


if __name__ == "__main__":
    main()
