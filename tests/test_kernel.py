"""The compiled parts of the batched forward model: the certificate's codes and the disk-cache
stamps that keep the compiled kernels in step with their sources."""

import hashlib
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import seislvl.ground as ground
from seislvl.ground import (
    certificate,
    forward_geometry,
    kernel,
    loss_lanes,
    pair_plane,
    refine,
)
from seislvl.ground import lanes as lanes_module
from seislvl.ground.lanes import LANES

GROUND = Path(ground.__file__).parent


def _sha256(*names):
    h = hashlib.sha256()
    for name in names:
        h.update((GROUND / name).read_bytes())
    return h.hexdigest()


#: The files whose functions the compiled driver of kernel.py holds, in the order of its stamp.
KERNEL_FILES = (
    "fused.py",
    "lanes.py",
    "certificate.py",
    "loss_lanes.py",
    "pair_plane.py",
    "refine.py",
)


def test_cache_stamps_match_the_sources():
    """Numba's disk cache is invalidated only by a change to the file of the cached function:
    the modules whose compiled code holds another module's functions or constants carry that
    module's digest, so changing one changes the other (set the value the message gives)."""
    lanes = _sha256("lanes.py")
    assert certificate.LANES_SOURCE_SHA256 == lanes, f"LANES_SOURCE_SHA256 = {lanes!r}"
    assert loss_lanes.LANES_SOURCE_SHA256 == lanes, f"LANES_SOURCE_SHA256 = {lanes!r}"
    assert pair_plane.LANES_SOURCE_SHA256 == lanes, f"LANES_SOURCE_SHA256 = {lanes!r}"
    assert refine.LANES_SOURCE_SHA256 == lanes, f"LANES_SOURCE_SHA256 = {lanes!r}"
    fused = _sha256("fused.py")
    assert lanes_module.FUSED_SOURCE_SHA256 == fused, f"FUSED_SOURCE_SHA256 = {fused!r}"
    assert refine.FUSED_SOURCE_SHA256 == fused, f"FUSED_SOURCE_SHA256 = {fused!r}"
    both = _sha256(*KERNEL_FILES)
    assert kernel.KERNEL_SOURCES_SHA256 == both, f"KERNEL_SOURCES_SHA256 = {both!r}"


def test_the_compiled_rule_holds_the_rules_constants():
    """The certificate writes out the constants of seislvl.model.horizontal (compiled in, so a
    change of the rule must change certificate.py, which invalidates Numba's cache)."""
    import seislvl.model.horizontal as rule

    for name, value in certificate.RULE_CONSTANTS.items():
        assert getattr(rule, name) == value, f"RULE_CONSTANTS[{name!r}] = {getattr(rule, name)!r}"


def test_certified_pairs_over_several_blocks(fig13):
    """More draws than one block of lanes, an uneven count: every draw gets a code and the
    certified ones frequencies and azimuths in [0, 180)."""
    rng = np.random.default_rng(4)
    n = 2 * LANES + 37
    kh, cg, kv = (10 ** rng.uniform(lo, hi, (n, 3)) for lo, hi in ((4, 7), (2, 6), (5, 8)))
    geo = forward_geometry(fig13)
    cols, code = kernel.certified_pairs(
        geo.u, geo.legs, kh, cg, kv, platform_mass_kg=geo.platform_mass_kg
    )
    out = cols.stacked()
    assert out.shape == (n, 14) and code.shape == (n,)
    assert all(f.flags.c_contiguous and f.shape[0] == n for f in cols[:4])
    assert cols.ground_share.shape == cols.loss_factor.shape == (0, 2)  # no loss asked for
    assert cols.q_change.shape == (0,)
    ok = code == 0
    assert ok.mean() > 0.95
    assert np.all(np.isnan(out[~ok]))
    assert np.all(out[ok, 0] <= out[ok, 1])
    assert np.all((out[ok, 2:4] >= 0) & (out[ok, 2:4] < 180))
    assert np.all(np.isin(out[ok, 8], [0, 1, 2, 3]))


def test_projectors_split_each_attachment(fig13):
    geo = forward_geometry(fig13)
    ph, pv = kernel.projectors(geo.u)
    rows = geo.u.reshape(3, 3, 6)
    for i in range(3):
        assert np.allclose(ph[i] + pv[i], rows[i].T @ rows[i])


def test_pair_without_margins(fig13):
    """margins=False: the same pair where both certify it, the margins NaN, no draw failed on
    a margin (code 10), and no more uncertified draws than with the margins."""
    rng = np.random.default_rng(8)
    n = 4 * LANES
    kh, cg, kv = (10 ** rng.uniform(lo, hi, (n, 3)) for lo, hi in ((4, 7), (2, 6), (5, 8)))
    geo = forward_geometry(fig13)
    args = (geo.u, geo.legs, kh, cg, kv)
    full, code = kernel.certified_pairs(*args, platform_mass_kg=geo.platform_mass_kg)
    bare, code_bare = kernel.certified_pairs(
        *args, platform_mass_kg=geo.platform_mass_kg, margins=False
    )
    full, bare = full.stacked(), bare.stacked()
    assert not np.any(code_bare == 10)
    assert np.count_nonzero(code_bare) <= np.count_nonzero(code)
    both = (code == 0) & (code_bare == 0)
    np.testing.assert_allclose(bare[both, :2], full[both, :2], rtol=1e-12)
    d = np.abs(bare[both, 2:4] - full[both, 2:4])
    assert np.all(np.isnan(d) == np.isnan(full[both, 2:4]))
    assert np.all(np.nan_to_num(np.minimum(d, 180 - d)) < 1e-9)
    assert np.all(np.isnan(bare[code_bare == 0, 4:8]))


@settings(max_examples=40, deadline=None)
@given(st.integers(min_value=0, max_value=300), st.integers(min_value=0, max_value=2**32 - 1))
def test_split_alike_is_numpy_s_comparison(n, seed):
    """:func:`seislvl.ground.kernel.split_alike`: the draws whose three feet differ and those
    whose feet are alike (all three of ``kh_g``, ``C_g``, ``kv_g``), ascending, as NumPy's
    comparisons of the columns name them; draws alike in one or two of the three count as
    differing."""
    rng = np.random.default_rng(seed)
    cols = [rng.choice([1.0, 2.0], size=(n, 3)) for _ in range(3)]
    for c in cols:  # many rows alike in every parameter
        same = rng.random(n) < 0.5
        c[same] = c[same, :1]
    kh, cg, kv = (np.ascontiguousarray(c) for c in cols)
    alike = np.ones(n, dtype=bool)
    for a in (kh, cg, kv):
        alike &= (a[:, 0] == a[:, 1]) & (a[:, 1] == a[:, 2])
    differ, equal = kernel.split_alike(kh, cg, kv)
    np.testing.assert_array_equal(differ, np.flatnonzero(~alike))
    np.testing.assert_array_equal(equal, np.flatnonzero(alike))


def test_certified_pairs_frequencies_only(fig13):
    """``frequencies_only``: the frequencies and the codes of the full output without
    margins, bit for bit, and no rows in the fields not asked for (the kernel writes the
    frequencies only)."""
    rng = np.random.default_rng(11)
    n = 3 * LANES + 5
    kh, cg, kv = (10 ** rng.uniform(lo, hi, (n, 3)) for lo, hi in ((4, 7), (2, 6), (5, 8)))
    kh[:40] = kh[:40, :1]  # some draws with their feet alike
    cg[:40] = cg[:40, :1]
    kv[:40] = kv[:40, :1]
    geo = forward_geometry(fig13)
    args = (geo.u, geo.legs, kh, cg, kv)
    kw = {"platform_mass_kg": geo.platform_mass_kg, "margins": False}
    wide, code = kernel.certified_pairs(*args, **kw)
    narrow, code_narrow = kernel.certified_pairs(*args, **kw, frequencies_only=True)
    assert narrow.frequency_hz.shape == (n, 2)
    assert [f.shape[0] for f in narrow[1:]] == [0] * 6
    np.testing.assert_array_equal(code_narrow, code)
    np.testing.assert_array_equal(narrow.frequency_hz, wide.frequency_hz)
