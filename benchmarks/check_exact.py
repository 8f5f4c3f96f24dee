"""The batched forward model's frequencies against exact eigenvalues, on 1e6 draws.

Run: ``python benchmarks/check_exact.py [--draws 1000000] [--seed 0]``.  For per-foot and
shared-foot draws (log-uniform kh_g 1e4-1e7 N/m, C_g 1e2-1e6 N m/rad, kv_g 1e5-1e8 N/m) on
the fig13 and fig14 geometries, every frequency of
:func:`seislvl.ground.forward.horizontal_frequencies` is compared with the nearest exact
eigenvalue of the 21-DOF problem: ``K = B^T W B`` (springs between points), so the
eigenvalues are the squared singular values of ``sqrt(W) B L^-T`` (``M = L L^T``), to about
1e-14 relative, while an eigen-solver on ``L^-1 K L^-T`` is off by up to ~1e-9 where the
leg-tilt modes are stiff (``../shared/design/forward-kernel.md``).  Only ``W`` depends on the
draw, so the constant ``B L^-T`` is scaled row by row and the singular values are taken in
batches.  It prints, per geometry and kind of draw, the largest relative error and how many
draws exceed 1e-11 (the tests' tolerance), and exits 1 if any does.  The default seed is 0.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from seislvl.ground import forward_geometry, horizontal_frequencies
from seislvl.model import get_preset
from seislvl.model.matrices import link_rows, link_stiffness, mass_matrix

#: Rows of :func:`seislvl.model.matrices.link_stiffness` per leg holding each ground link.
_KH, _KV, _CG = (3, 4), (5,), (8, 9)
_ROWS = 10
_TOL = 1e-11
_BATCH = 20_000


def _draws(rng: np.random.Generator, n: int, per_foot: bool) -> tuple[np.ndarray, ...]:
    cols = 3 if per_foot else 1
    out = []
    for lo, hi in ((4, 7), (2, 6), (5, 8)):
        x = 10 ** rng.uniform(lo, hi, (n, cols))
        out.append(np.ascontiguousarray(np.repeat(x, 3, axis=1) if cols == 1 else x))
    return tuple(out)


def exact_eigenvalues(config, kh: np.ndarray, cg: np.ndarray, kv: np.ndarray) -> np.ndarray:
    """All 21 eigenvalues [rad^2/s^2] of each draw (N, 21), ascending, from the singular
    values of ``sqrt(W) B L^-T``."""
    w0 = link_stiffness(config)
    if not np.all(np.isfinite(w0)):
        raise SystemExit("check_exact: the geometry has a rigid link (infinite stiffness)")
    keep = w0 > 0  # rows without a link are left out (the ground's links are all kept)
    lower = np.linalg.cholesky(mass_matrix(config))
    g = np.linalg.solve(lower, link_rows(config).T).T  # B L^-T, (30, 21)
    n = kh.shape[0]
    lam = np.empty((n, g.shape[1]))
    for start in range(0, n, _BATCH):
        stop = min(start + _BATCH, n)
        w = np.broadcast_to(w0, (stop - start, w0.size)).copy()
        for leg in range(3):
            for rows, values in ((_KH, kh), (_KV, kv), (_CG, cg)):
                for r in rows:
                    w[:, leg * _ROWS + r] = values[start:stop, leg]
        a = np.sqrt(w[:, keep])[:, :, None] * g[keep][None]
        s = np.linalg.svd(a, compute_uv=False)
        lam[start:stop] = np.sort(s**2, axis=1)
    return lam


def _positive(text: str) -> int:
    """A positive whole number of draws (argparse ends a bad one with a line and code 2)."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"--draws must be a whole number >= 1, got {text!r}")
    return value


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--draws", type=_positive, default=1_000_000)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    failed = False
    print(f"{'geometry':10} {'draws':10} {'worst rel. error':>17} {'above 1e-11':>12} {'s':>6}")
    for name in ("fig13", "fig14"):
        config = get_preset(name).config
        geo = forward_geometry(config)
        for per_foot in (True, False):
            t0 = time.perf_counter()
            rng = np.random.default_rng(args.seed)
            kh, cg, kv = _draws(rng, args.draws, per_foot)
            f = horizontal_frequencies(geo, kh_g=kh, c_g=cg, kv_g=kv)
            lam = exact_eigenvalues(config, kh, cg, kv)
            got = (2 * np.pi * f) ** 2  # (N, 2)
            nearest = np.take_along_axis(
                lam, np.argmin(np.abs(lam[:, None, :] - got[:, :, None]), axis=2), axis=1
            )
            rel = np.abs(np.sqrt(got / nearest) - 1.0)
            bad = int(np.count_nonzero(~(rel <= _TOL)))
            failed |= bad > 0
            kind = "per-foot" if per_foot else "shared"
            worst = float(np.nanmax(rel))
            took = time.perf_counter() - t0
            print(f"{name:10} {kind:10} {worst:17.2e} {bad:12d} {took:6.0f}", flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    if main():  # (a plain return under benchmarks/run.py, which runs every script in turn)
        sys.exit(1)
