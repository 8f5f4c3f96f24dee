"""One block of the batched forward model's lanes for the tests that call its compiled
stages directly (the start, the Newton steps, the modal loss): the ground values of a block
of per-foot draws and the stages' workspaces, as the kernel's driver lays them out."""

import numpy as np

from seislvl.ground.lanes import LANES, ROW
from seislvl.ground.refine import BUFFER_SIZE


def ground_block(rng):
    """Per-foot kh_g, kv_g and C_g of one block (3, ROW), log-uniform over the prior ranges
    (1e4-1e7 N/m, 1e5-1e8 N/m, 1e2-1e6 N m/rad), the padding past the lanes zero."""
    khg, kvg, cg = (np.zeros((3, ROW)) for _ in range(3))
    khg[:, :LANES] = 10 ** rng.uniform(4, 7, (3, LANES))
    cg[:, :LANES] = 10 ** rng.uniform(2, 6, (3, LANES))
    kvg[:, :LANES] = 10 ** rng.uniform(5, 8, (3, LANES))
    return khg, kvg, cg


def start_workspace():
    """The start's and the Newton steps' arrays: ``y``, ``lam0``, the start's ``wk``, the
    Jacobi's ``jw`` and ``jw32``, the refined modes' ``out`` (lam, s, hx, hy, ke, z, dd,
    dks, step) and the steps' ``buf``."""
    f32 = np.float32
    return dict(
        y=np.empty((6, 6, ROW)),
        lam0=np.empty((6, ROW)),
        wk=(
            np.empty((6, 6, ROW)),
            np.empty((6, 6, ROW)),
            np.empty((6, ROW)),
            np.empty((6, 6, ROW)),
            np.empty(LANES),
        ),
        jw=(np.empty((6, 6, LANES)), np.empty((6, 6, LANES)), *(np.empty(LANES) for _ in range(3))),
        jw32=(
            np.empty((6, 6, LANES), f32),
            np.empty((6, 6, LANES), f32),
            *(np.empty(LANES, f32) for _ in range(3)),
        ),
        out=(
            *(np.empty((6, LANES)) for _ in range(5)),
            np.empty((6, 6, LANES)),
            np.empty((6, 9, LANES)),
            np.empty((6, 6, LANES)),
            np.empty((6, LANES)),
        ),
        buf=np.empty(BUFFER_SIZE),
    )
