"""The forward kernel's answers to fixed draws, from a process of their own:
``python tests/first_run.py OUT.npy`` writes them (``conftest.first_run_process``).

On a cold cache that process is a first run: it compiles the kernel (in a process of its
own, :func:`seislvl.ground.kernel.certified_pairs`) and then loads it from the cache.
``tests/conftest.py`` starts it with the test run, and ``tests/test_warm.py`` compares its
answers with those of processes that found the kernel cached.
"""

import sys

import numpy as np


def answers() -> np.ndarray:
    """Per-foot fig13 draws with a ground Q: each draw's frequencies, azimuths, margins, Q
    and Q coupling, one row each (N, 12)."""
    from seislvl import preset_config
    from seislvl.ground import LinkLoss, forward_geometry, horizontal_modes

    rng = np.random.default_rng(7)
    n = 4000
    res = horizontal_modes(
        forward_geometry(preset_config("fig13")),
        kh_g=10 ** rng.uniform(4, 7, (n, 3)),
        c_g=10 ** rng.uniform(2, 6, (n, 3)),
        kv_g=10 ** rng.uniform(5, 8, (n, 3)),
        loss=LinkLoss.ground(33.0),
    )
    return np.column_stack(
        [
            res.horizontal_frequencies_hz,
            res.direction_deg,
            res.margin.reshape(n, 4),
            res.quality_factor,
            res.q_coupling,
        ]
    )


if __name__ == "__main__":
    np.save(sys.argv[1], answers())
