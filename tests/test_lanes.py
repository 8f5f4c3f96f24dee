"""Scalar helpers of the batched forward model's lanes (``seislvl.ground.lanes``), against
libm and the definitions they replace."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from seislvl.ground.lanes import LANES, azimuth_deg, closest_pairs


def _reference(ux, uy):
    """The azimuth as the kernel took it before: ``math.atan2`` of the representative with
    ``ux > 0`` (or ``ux = 0, uy > 0``), 0 within 1e-9 degrees of 0, in [0, 180)."""
    if ux < 0.0 or (ux == 0.0 and uy < 0.0):
        ux, uy = -ux, -uy
    az = math.degrees(math.atan2(uy, ux))
    if abs(az) < 1e-9:
        az = 0.0
    return az + 180.0 if az < 0.0 else az


finite = st.floats(allow_nan=False, allow_infinity=False, min_value=-1e150, max_value=1e150)


@settings(max_examples=3000, deadline=None)
@given(finite, finite)
def test_azimuth_is_libm_s_atan2_to_round_off(ux, uy):
    """Within 3e-14 degrees (a few units in the last place of 180) of libm's ``atan2``, in
    [0, 180), the same for the opposite vector (a mode's sign is free)."""
    if ux == 0.0 and uy == 0.0:
        return
    got = azimuth_deg(ux, uy)
    assert 0.0 <= got < 180.0
    assert abs(got - _reference(ux, uy)) <= 3e-14
    assert azimuth_deg(-ux, -uy) == got


def test_azimuth_on_the_axes_the_diagonals_and_the_zero_threshold():
    """The axes and diagonals exactly, and the 1e-9 degree threshold at 0 on both sides
    (just below 180 stays 180 less the angle)."""
    cases = [((1.0, 0.0), 0.0), ((0.0, 1.0), 90.0), ((0.0, -1.0), 90.0), ((-1.0, 0.0), 0.0),
             ((-1.0, -0.0), 0.0), ((1.0, 1.0), 45.0), ((1.0, -1.0), 135.0),
             ((-1.0, 1.0), 135.0), ((1.0, 1e-12), 0.0), ((1.0, -1e-12), 0.0)]  # fmt: skip
    for (ux, uy), want in cases:
        assert azimuth_deg(ux, uy) == want, (ux, uy)
    tiny = math.radians(2e-9)
    assert abs(azimuth_deg(1.0, tiny) - 2e-9) < 1e-22
    assert abs(azimuth_deg(1.0, -tiny) - (180.0 - 2e-9)) < 1e-12


def test_azimuth_over_a_dense_circle():
    """100,000 directions around the circle (each octant of the reduction) within 1e-13
    degrees of their angle taken into [0, 180)."""
    deg = np.linspace(0.0, 360.0, 100_001)[:-1]
    got = np.array([azimuth_deg(math.cos(t), math.sin(t)) for t in np.radians(deg)])
    want = np.mod(deg, 180.0)
    err = np.abs(got - want)
    err = np.minimum(err, 180.0 - err)  # 180 is 0
    assert err.max() < 1e-13  # cos and sin of the rounded radians: ~1e-14 rad at 360 degrees


def test_no_loop_over_the_lanes_calls_the_builtin_max_or_min():
    """Numba's builtin ``max`` and ``min`` are calls, and a loop with a call is not vectorised
    (LLVM's vectoriser remarks): the compiled modules' loops over the lanes take
    ``lanes.fmax`` and ``lanes.fmin`` (compiled inline) instead.  Checked on their source:
    no ``max(``/``min(`` call in the body of a ``for ln in range(...)`` loop, and the helpers
    those loops call are compiled inline."""
    import ast
    from pathlib import Path

    import seislvl.ground as ground

    root = Path(ground.__file__).parent
    inline = set()
    trees = {}
    for name in ("lanes", "certificate", "loss_lanes", "refine", "pair_plane", "kernel", "fused"):
        tree = ast.parse((root / f"{name}.py").read_text())
        trees[name] = tree
        for fn in ast.walk(tree):
            if isinstance(fn, ast.FunctionDef):
                for dec in fn.decorator_list:
                    kw = {k.arg: k.value for k in getattr(dec, "keywords", [])}
                    if (
                        isinstance(kw.get("inline"), ast.Constant)
                        and kw["inline"].value == "always"
                    ):
                        inline.add(fn.name)
    assert {"fmax", "fmin", "leg_weights", "leg_poles", "azimuth_deg"} <= inline
    lane_loops = 0
    for name, tree in trees.items():
        for loop in ast.walk(tree):
            if not (isinstance(loop, ast.For) and isinstance(loop.target, ast.Name)):
                continue
            if loop.target.id != "ln":
                continue
            lane_loops += 1
            body = [node for stmt in loop.body for node in ast.walk(stmt)]
            for node in body:
                if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
                    assert node.func.id not in ("max", "min"), (name, node.lineno)
    assert lane_loops > 60


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.integers(min_value=1, max_value=40), min_size=1, max_size=4),
    st.sampled_from([np.float64, np.float32, np.int64, np.bool_]),
)
def test_aligned_empty_starts_on_a_cache_line(shape, dtype):
    """The kernel's arrays start on a 64-byte boundary, whatever their shape and dtype (Numba
    aligns its own to 32 bytes only), C-contiguous, of the shape and dtype asked for, and
    writable to their last element."""
    from seislvl.ground.lanes import aligned_empty

    a = aligned_empty(tuple(shape), dtype)
    assert a.ctypes.data % 64 == 0
    assert a.shape == tuple(shape) and a.dtype == np.dtype(dtype)
    assert a.flags.c_contiguous
    a.ravel()[-1] = 1
    assert a.ravel()[-1] == 1


def test_the_compiled_modules_take_their_arrays_on_a_cache_line():
    """No compiled function of the kernel's modules allocates with NumPy's ``empty``,
    ``zeros``, ``ones``, ``full``, their ``*_like``, ``copy`` or ``array`` but
    :func:`seislvl.ground.lanes.aligned_empty` itself (an array from
    Numba's allocator may start mid-line: ``benchmarks/bench_forward.py --alignment``)."""
    import ast
    from pathlib import Path

    import seislvl.ground as ground

    root = Path(ground.__file__).parent
    compiled = 0
    for name in ("lanes", "certificate", "loss_lanes", "refine", "pair_plane", "kernel", "fused"):
        tree = ast.parse((root / f"{name}.py").read_text())
        for fn in ast.walk(tree):
            if not isinstance(fn, ast.FunctionDef) or fn.name == "aligned_empty":
                continue
            decorators = [ast.unparse(d) for d in fn.decorator_list]
            if not any(d.startswith("numba.njit") for d in decorators):
                continue
            compiled += 1
            for node in ast.walk(fn):
                if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
                    call = ast.unparse(node.func)
                    allocations = ("empty", "zeros", "ones", "full", "copy", "array")
                    allocations += tuple(f"{a}_like" for a in ("empty", "zeros", "ones", "full"))
                    assert call not in [f"np.{a}" for a in allocations], (name, fn.name)
    assert compiled > 30


def test_the_alignment_benchmark_runs():
    """``benchmarks/bench_forward.py --alignment`` (the figure :func:`aligned_empty`'s
    docstring cites) runs on a few blocks and prints both timings and their ratio; their
    values are the benchmark's to judge, not a unit test's."""
    import re
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[1] / "benchmarks" / "bench_forward.py"
    out = subprocess.run(
        [sys.executable, str(script), "--alignment", "--draws", "1280"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert out.returncode == 0, out.stdout + out.stderr
    assert "buffer on a line" in out.stdout and "buffer 32 bytes off" in out.stdout
    ratio = re.search(r"32 bytes off / on a line: ([0-9.]+)", out.stdout)
    assert ratio is not None and float(ratio.group(1)) > 0


def _closest_pair(lam, nref):
    """The closest two of the first ``nref`` values, lane by lane: the first pair of the
    closest in the order (0, 1), (0, 2), ..., (1, 2), ..., lower value first."""
    best = None
    for i in range(nref):
        for j in range(i + 1, nref):
            if best is None or abs(lam[i] - lam[j]) < abs(lam[best[0]] - lam[best[1]]):
                best = (i, j)
    i, j = best
    return (j, i) if lam[j] < lam[i] else (i, j)


@settings(max_examples=40, deadline=None)
@given(
    nref=st.integers(2, 6),
    seed=st.integers(0, 2**32 - 1),
    levels=st.integers(2, 50),
)
def test_closest_pairs_across_the_lanes(nref, seed, levels):
    """closest_pairs against the pair found lane by lane, ties included (eigenvalues drawn
    from a few levels, so that equal gaps and equal values occur): the indices, the gap
    lam[dj] - lam[di] and lam[dj], bit for bit."""
    rng = np.random.default_rng(seed)
    lam = rng.integers(1, levels + 1, (6, LANES)) * 1.25e3
    pair = (
        np.empty(LANES, np.int64),
        np.empty(LANES, np.int64),
        np.empty(LANES),
        np.empty(LANES),
    )
    closest_pairs(lam, nref, pair)
    for ln in range(LANES):
        di, dj = _closest_pair(lam[:, ln], nref)
        assert (pair[0][ln], pair[1][ln]) == (di, dj)
        assert pair[2][ln] == lam[dj, ln] - lam[di, ln]
        assert pair[3][ln] == lam[dj, ln]
