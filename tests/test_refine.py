"""The Newton refinement of the batched forward model (``seislvl.ground.refine``): the modes
that a loss's coupling estimate needs beyond the rule's three take one Newton step
(``kernel._LOSS_STEPS``); that step brings them to their converged eigenvalues."""

import numpy as np
from kernel_blocks import ground_block, start_workspace

from seislvl.ground import forward_geometry
from seislvl.ground.kernel import projectors
from seislvl.ground.lanes import LANES, guyan_start
from seislvl.ground.refine import newton_refine, refine_modes
from seislvl.model import get_preset


def test_one_newton_step_brings_the_other_modes_to_their_converged_eigenvalues():
    """Fig. 14 (three different legs), 20 blocks of per-foot draws over the prior ranges, the
    float32 and the float64 start: after the rule's three modes, one step on the other three
    leaves them within 1e-6 of the eigenvalue that four more steps converge to (most at
    round-off: the median within 1e-13), where the start alone is off by more than 1e-4 on
    some; their
    vectors' kinetic energies within 1e-3 (the vector's error is the square root of the
    eigenvalue's)."""
    geo = forward_geometry(get_preset("fig14").config)
    ph, pv = projectors(geo.u)
    rng = np.random.default_rng(21)
    for single in (True, False):
        one_err, start_err = [], []
        for _ in range(20):
            khg, kvg, cg = ground_block(rng)
            w = start_workspace()
            y, lam0 = w["y"], w["lam0"]
            guyan_start(
                ph, pv, khg, kvg, cg, geo.legs, 3, single, y, lam0, w["wk"], w["jw"], w["jw32"]
            )
            lam, s, hx, hy, ke, z, dd, dks, step = w["out"]
            modes = (lam, s, hx, hy, ke, z, dd, dks, step, w["buf"])
            newton_refine(geo.u, khg, kvg, cg, geo.legs, y, lam0, 3, 2, *modes)
            refine_modes(geo.legs, lam0, 3, 6, 1, 1, *modes)
            one, ke_one = lam[3:].copy(), ke[3:].copy()
            refine_modes(geo.legs, lam0, 3, 6, 5, 5, *modes)
            one_err.append(np.abs(one / lam[3:] - 1).ravel())
            start_err.append(np.abs(lam0[3:, :LANES] / lam[3:] - 1).ravel())
            np.testing.assert_allclose(ke_one, ke[3:], rtol=1e-3)
        one_err = np.concatenate(one_err)
        start_err = np.concatenate(start_err)
        assert start_err.max() > 1e-4  # the start alone would not do
        assert one_err.max() < 1e-6, one_err.max()
        assert np.median(one_err) < 1e-13


def test_the_modes_for_the_loss_alone_keep_what_it_reads():
    """``vectors=False`` (the modes refined for the loss's coupling only): the same
    eigenvalues, energies and attachment displacements as with every output, bit for bit,
    and the vectors, shares and steps of those modes left as they were."""
    geo = forward_geometry(get_preset("fig14").config)
    ph, pv = projectors(geo.u)
    rng = np.random.default_rng(7)
    khg, kvg, cg = ground_block(rng)
    runs = []
    for vectors in (True, False):
        w = start_workspace()
        y, lam0 = w["y"], w["lam0"]
        guyan_start(ph, pv, khg, kvg, cg, geo.legs, 3, True, y, lam0, w["wk"], w["jw"], w["jw32"])
        out = w["out"]
        for a in out:
            a.fill(-7.0)
        modes = (*out, w["buf"])
        newton_refine(geo.u, khg, kvg, cg, geo.legs, y, lam0, 3, 2, *modes)
        refine_modes(geo.legs, lam0, 3, 6, 1, 1, *modes, vectors)
        runs.append(out)
    full, bare = runs
    lam, s, hx, hy, ke, z, dd, dks, step = range(9)
    for f in (lam, ke, dd):
        np.testing.assert_array_equal(bare[f], full[f])
    for f in (s, hx, hy, z, dks, step):
        np.testing.assert_array_equal(bare[f][:3], full[f][:3])
        assert np.all(bare[f][3:] == -7.0)
