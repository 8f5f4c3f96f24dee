"""Write ``src/seislvl/ground/fused.py``: loops of the batched forward model written out,
one compiled loop over the lanes for what the loops of :mod:`seislvl.ground.lanes` do in
dozens.

Run: ``python tools/gen_fused.py`` (``tests/test_fused.py`` checks that the module is what
this script writes).  Each function is one loop over the lanes whose body holds every
intermediate in registers (the Newton step: the condensed legs, T(lambda), its 5 x 5 Schur
system and the new vector; the start: the Guyan pencil, its Cholesky factor and transform,
and the sorting network of its modes; the eigen-residual)
and reads and writes flat arrays at offsets fixed here: the Newton step one buffer, so that
the compiler proves its loads and stores independent and vectorises it without run-time
aliasing checks; the start a few arrays, one check per pair of them (with the rows of
arrays of unknown shape the compiler needs a check per pair of rows, gives up, and leaves
the loop scalar).  Every array's rows are :data:`ROW` doubles
apart, a little more than the lanes: a power-of-two row stride puts the rows one lane reads
on a few cache sets, which evict each other (the Newton step took twice as long).
"""

from __future__ import annotations

import sys
from pathlib import Path

#: Draws per SIMD block ("lanes"), written into the module (:data:`seislvl.ground.lanes.LANES`).
LANES = 128
ROW = LANES + 8
#: Numba's options of every lane function, written into the module (``error_model="numpy"``
#: lets the loops vectorise; ``contract`` lets the compiler fuse multiply-adds).
JIT_OPTIONS = '{"cache": True, "error_model": "numpy", "fastmath": {"contract"}}'
#: The buffer's regions (name, rows), in order.
REGIONS = (
    ("lam", 1), ("khg", 3), ("kvg", 3), ("cg", 3), ("gm", 21), ("q", 126), ("y", 36),
    ("w", 54), ("z", 6), ("d", 9), ("dk", 6), ("ke", 1), ("step", 1),
)  # fmt: skip
OFFSET = {}
_row = 0
for _name, _rows in REGIONS:
    OFFSET[_name] = _row
    _row += _rows
ROWS = _row
TARGET = Path(__file__).resolve().parents[1] / "src" / "seislvl" / "ground" / "fused.py"


def _pk(a: int, b: int) -> int:
    a, b = min(a, b), max(a, b)
    return a * 6 - (a * (a - 1)) // 2 + b - a


def _at(region: str, row: int = 0) -> str:
    return f"b[{(OFFSET[region] + row) * ROW} + ln]"


def _leg_constants() -> list[str]:
    """Each leg's constants as scalars, before a function's loop over the lanes."""
    return [
        f"    khp{i}, kvp{i}, m{i}, jt{i}, h{i} = legs[{i}, 0], legs[{i}, 1], "
        f"legs[{i}, 2], legs[{i}, 3], legs[{i}, 4]"
        for i in range(3)
    ]


def _condensed_legs(lam: str, khg, cg, kvg, c: str, derivatives: bool) -> list[str]:
    """Per leg the condensed attachment stiffnesses ``kh{i}``, ``kv{i}`` at ``lam`` (and, where
    ``derivatives``, ``dkh{i}``, ``dkv{i}``: their d/dlambda), as :func:`lanes.leg_weights`
    and the vertical link take them; ``khg(i)``, ``cg(i)``, ``kvg(i)`` the expressions of the
    ground's values, ``c`` the name of the torque's variable."""
    o = []
    for i in range(3):
        o += [
            f"g = {khg(i)}",
            f"{c} = {cg(i)}",
            f"a11 = khp{i} + g - {lam} * m{i}",
            f"a12 = (khp{i} - g) * h{i}",
            f"a22 = (khp{i} + g) * h{i} * h{i} + {c} - {lam} * jt{i}",
            f"f = khp{i} / (a11 * a22 - a12 * a12)",
            f"w1 = (a22 - a12 * h{i}) * f",
            f"w2 = (a11 * h{i} - a12) * f",
            f"kh{i} = khp{i} - khp{i} * (w1 + h{i} * w2)",
        ]
        if derivatives:
            o.append(f"dkh{i} = -(m{i} * w1 * w1 + jt{i} * w2 * w2)")
        o += [f"az = {kvg(i)} - {lam} * m{i}", f"wz = kvp{i} / (kvp{i} + az)", f"kv{i} = wz * az"]
        if derivatives:
            o.append(f"dkv{i} = -m{i} * wz * wz")
    return o


def _step(j: int) -> list[str]:
    """The step of mode ``j`` of :func:`seislvl.ground.refine.newton_refine`: the condensed
    legs at ``lam``, ``T(lam)``, the Schur system of the mode's pivot (no pivoting), the new
    vector and the step, in the order the loops it replaced took them."""
    o = [
        "",
        "",
        "@numba.njit(**JIT_OPTIONS)",
        f"def step_{j}(b, legs):",
        f'    """Newton step of mode {j} on every lane of the buffer ``b`` (module docstring)."""',
    ]
    o += _leg_constants()
    o.append(f"    for ln in range({LANES}):")
    a = o.append
    ind = "        "
    a(ind + f"lam = {_at('lam')}")
    # the condensed legs at lam (lanes.leg_weights)
    legs_at = _condensed_legs(
        "lam", lambda i: _at("khg", i), lambda i: _at("cg", i), lambda i: _at("kvg", i), "c", True
    )
    o += [ind + line for line in legs_at]
    for k in range(21):  # T(lam) = sum k q - lam G, packed
        a(ind + f"t{k} = -lam * {_at('gm', k)}")
        for i in range(3):
            qh = _at("q", 2 * i * 21 + k)
            qv = _at("q", (2 * i + 1) * 21 + k)
            a(ind + f"t{k} += kh{i} * {qh} + kv{i} * {qv}")
    idx = [k1 + (k1 >= j) for k1 in range(5)]
    for k1 in range(5):  # the Schur system of mode j's pivot
        for k2 in range(5):
            a(ind + f"a{k1}{k2} = t{_pk(idx[k1], idx[k2])}")
        a(ind + f"a{k1}5 = -t{_pk(idx[k1], j)}")
    for k in range(5):
        a(ind + f"p{k} = 1.0 / a{k}{k}")
        for i in range(k + 1, 5):
            a(ind + f"fl = a{i}{k} * p{k}")
            for c in range(k + 1, 6):
                a(ind + f"a{i}{c} -= fl * a{k}{c}")
    for k in range(4, -1, -1):
        a(ind + f"s = a{k}5")
        for c in range(k + 1, 5):
            a(ind + f"s -= a{k}{c} * x{idx[c]}")
        a(ind + f"x{idx[k]} = s * p{k}")
    a(ind + f"x{j} = 1.0")
    a(ind + "acc = " + " + ".join(f"t{_pk(m, j)} * x{m}" for m in range(6)))
    for r in range(6):  # z = Y x
        a(ind + f"z{r} = 0.0")
        for m in range(6):
            a(ind + f"z{r} += {_at('y', r * 6 + m)} * x{m}")
        a(ind + f"{_at('z', r)} = z{r}")
    a(ind + "e = 0.0")
    for r in range(6):
        a(ind + f"e += z{r} * z{r}")
    for jc in range(9):  # d = W x
        a(ind + f"d{jc} = 0.0")
        for m in range(6):
            a(ind + f"d{jc} += {_at('w', jc * 6 + m)} * x{m}")
        a(ind + f"{_at('d', jc)} = d{jc}")
    for i in range(3):
        a(ind + f"e -= dkh{i} * (d{3 * i}**2 + d{3 * i + 1}**2)")
        a(ind + f"e -= dkv{i} * d{3 * i + 2}**2")
        a(ind + f"{_at('dk', 2 * i)} = dkh{i}")
        a(ind + f"{_at('dk', 2 * i + 1)} = dkv{i}")
    a(ind + "inc = acc / e")
    a(ind + "lam += inc")
    a(ind + f"{_at('lam')} = lam")
    a(ind + f"{_at('ke')} = e")
    a(ind + f"{_at('step')} = inc / lam")
    return o


def _flat(row: int) -> str:
    return f"{row * ROW} + ln" if row else "ln"


def _row(name: str):
    """Row ``i`` of the flat array ``name`` as an expression of the lane ``ln``."""
    return lambda i: f"{name}[{_flat(i)}]"


def _start_pre() -> list[str]:
    """The Guyan pencil of :func:`seislvl.ground.lanes.guyan_start` and its transform, in
    the order the loops it replaced took them."""
    o = [
        "",
        "",
        "@numba.njit(**JIT_OPTIONS)",
        "def start_pre(khg, kvg, cg, ph, pv, legs, rl, rinv, c):",
        '    """The Guyan pencil K(0), I - K\'(0) of each lane from the flat (3 rows) ``khg``,',
        "    ``kvg``, ``cg``, its Cholesky factor into the flat ``rl`` (36 rows, ``6 i + k`` for",
        "    k <= i) and ``rinv`` (6 rows, the inverse diagonal), and the transformed",
        "    ``C = R^-1 K R^-T`` into the upper triangle of the flat ``c`` (36 rows, ``6 i + k``",
        '    for i <= k)."""',
    ]
    o += _leg_constants()
    for i in range(3):
        for r in range(6):
            for cc in range(r, 6):
                o.append(f"    ph{i}{r}{cc} = ph[{i}, {r}, {cc}]")
                o.append(f"    pv{i}{r}{cc} = pv[{i}, {r}, {cc}]")
    o.append(f"    for ln in range({LANES}):")
    a = o.append
    ind = "        "
    legs_at = _condensed_legs("0.0", _row("khg"), _row("cg"), _row("kvg"), "cc", True)
    o += [ind + line for line in legs_at]  # the condensed legs at lambda = 0
    for r in range(6):
        for cc in range(r, 6):
            a(ind + f"k{r}{cc} = 0.0")
            a(ind + f"b{r}{cc} = {1.0 if r == cc else 0.0}")
            for i in range(3):
                a(ind + f"k{r}{cc} += kh{i} * ph{i}{r}{cc} + kv{i} * pv{i}{r}{cc}")
                a(ind + f"b{r}{cc} -= dkh{i} * ph{i}{r}{cc} + dkv{i} * pv{i}{r}{cc}")
    sym = lambda name, r, cc: f"{name}{min(r, cc)}{max(r, cc)}"  # noqa: E731
    for j in range(6):  # Cholesky I - K'(0) = R R^T
        a(ind + f"acc = b{j}{j}")
        for k in range(j):
            a(ind + f"acc -= r{j}{k} * r{j}{k}")
        a(ind + "d = math.sqrt(acc)")
        a(ind + f"ri{j} = 1.0 / d")
        a(ind + f"rl[{_flat(j * 6 + j)}] = d")
        a(ind + f"rinv[{_flat(j)}] = ri{j}")
        for i in range(j + 1, 6):
            a(ind + f"acc = {sym('b', i, j)}")
            for k in range(j):
                a(ind + f"acc -= r{i}{k} * r{j}{k}")
            a(ind + f"r{i}{j} = acc * ri{j}")
            a(ind + f"rl[{_flat(i * 6 + j)}] = r{i}{j}")
    for cc in range(6):  # x = R^-1 K
        for i in range(6):
            a(ind + f"acc = {sym('k', i, cc)}")
            for k in range(i):
                a(ind + f"acc -= r{i}{k} * x{k}{cc}")
            a(ind + f"x{i}{cc} = acc * ri{i}")
    for cc in range(6):  # C = R^-1 x^T, its upper triangle
        for i in range(cc + 1):
            a(ind + f"acc = x{cc}{i}")
            for k in range(i):
                a(ind + f"acc -= r{i}{k} * t{k}{cc}")
            a(ind + f"t{i}{cc} = acc * ri{i}")
            a(ind + f"c[{_flat(i * 6 + cc)}] = t{i}{cc}")
    return o


def _start_sort() -> list[str]:
    """The sort of :func:`seislvl.ground.lanes.guyan_start`'s modes, most horizontal first:
    the same network of compare-and-swaps, in registers (the loop it replaced loaded and
    stored eight rows per compare)."""
    o = [
        "",
        "",
        "@numba.njit(**JIT_OPTIONS)",
        "def start_sort(y, lam0):",
        '    """The start\'s modes of each lane sorted by their horizontal share',
        "    ``y_x^2 + y_y^2`` (``y^T (I - K'(0)) y = 1``), the largest first, by a branch-free",
        "    network of compare-and-swaps (a stable sort): the columns of the flat ``y`` (36 rows,",
        '    ``6 r + m``) and the flat ``lam0`` (6 rows) in place."""',
        f"    for ln in range({LANES}):",
    ]
    a = o.append
    ind = "        "
    for m in range(6):
        a(ind + f"l{m} = lam0[{_flat(m)}]")
        for r in range(6):
            a(ind + f"y{r}{m} = y[{_flat(r * 6 + m)}]")
        a(ind + f"x{m} = y0{m}**2 + y1{m}**2")
    for sweep in range(5):  # each sweep moves the least horizontal of the rest to its end
        for m in range(5 - sweep):
            n = m + 1
            a(ind + f"sw = x{n} > x{m}")
            for v in ("x", "l", *(f"y{r}" for r in range(6))):
                a(ind + f"{v}{m}, {v}{n} = ({v}{n}, {v}{m}) if sw else ({v}{m}, {v}{n})")
    for m in range(6):
        a(ind + f"lam0[{_flat(m)}] = l{m}")
        for r in range(6):
            a(ind + f"y[{_flat(r * 6 + m)}] = y{r}{m}")
    return o


def _residual() -> list[str]:
    """The eigen-residual of :func:`seislvl.ground.lanes.eigen_residual` on the gathered
    modes, in the order its loops took it."""
    o = [
        "",
        "",
        "@numba.njit(**JIT_OPTIONS)",
        "def residual(lam, z, khg, kvg, cg, legs, u, res):",
        '    """``|T(lambda) z| / (lambda |z|)`` of each lane\'s mode from the flat ``lam``',
        "    (1 row), ``z`` (6 rows) and the ground's flat ``khg``, ``kvg``, ``cg`` (3 rows), into",
        '    the flat ``res`` (1 row)."""',
    ]
    o += _leg_constants()
    for jc in range(9):
        for r in range(6):
            o.append(f"    u{jc}{r} = u[{jc}, {r}]")
    o.append(f"    for ln in range({LANES}):")
    a = o.append
    ind = "        "
    a(ind + "lm = lam[ln]")
    legs_at = _condensed_legs("lm", _row("khg"), _row("cg"), _row("kvg"), "cc", False)
    o += [ind + line for line in legs_at]  # the condensed legs at lm
    for r in range(6):
        a(ind + f"z{r} = z[{_flat(r)}]")
        a(ind + f"acc{r} = -lm * z{r}")
    for jc in range(9):
        a(ind + "dot = 0.0")
        for r in range(6):
            a(ind + f"dot += u{jc}{r} * z{r}")
        k = f"kv{jc // 3}" if jc % 3 == 2 else f"kh{jc // 3}"
        for r in range(6):
            a(ind + f"acc{r} += {k} * dot * u{jc}{r}")
    a(ind + "num = 0.0")
    a(ind + "den = 0.0")
    for r in range(6):
        a(ind + f"num += acc{r}**2")
        a(ind + f"den += z{r}**2")
    a(ind + "res[ln] = math.sqrt(num / den) / lm")
    return o


def source() -> str:
    """The module's text."""
    head = [
        '"""Loops of the batched forward model written out (generated by ``tools/gen_fused.py``:',
        "edit that, not this).",
        "",
        "Each ``step_j(b, legs)`` is the Newton step of",
        ":func:`seislvl.ground.refine.newton_refine` on mode ``j``, on the buffer ``b`` of",
        ":data:`ROWS` rows of :data:`ROW` doubles (the first",
        ":data:`~seislvl.ground.lanes.LANES` of each used), laid out as :data:`OFFSET` says (row",
        "offsets of its regions). ``start_pre`` is the part of",
        ":func:`seislvl.ground.lanes.guyan_start` before its Jacobi, ``start_sort`` its sort of",
        "the modes after it, ``residual`` the eigen-residual of",
        ":func:`seislvl.ground.lanes.eigen_residual`. The generator's docstring says why they",
        "are written out.",
        '"""',
        "",
        "from __future__ import annotations",
        "",
        "import math",
        "",
        "import numba",
        "",
        "__all__ = [",
        *(
            f'    "{n}",'
            for n in (
                "OFFSET",
                "ROW",
                "ROWS",
                "residual",
                "start_pre",
                "start_sort",
                *(f"step_{j}" for j in range(6)),
            )
        ),
        "]",
        "",
        '#: Draws per SIMD block ("lanes").',
        f"LANES = {LANES}",
        '#: Numba\'s options of every lane function (``error_model="numpy"`` lets the loops',
        "#: vectorise).",
        f"JIT_OPTIONS = {JIT_OPTIONS}",
        f"#: Doubles per row of every array (the {LANES} lanes and {ROW - LANES} of padding).",
        f"ROW = {ROW}",
        "#: Rows of the buffer.",
        f"ROWS = {ROWS}",
        "#: Row offset of each region of the buffer.",
        "OFFSET = {",
    ]
    head += [f'    "{name}": {OFFSET[name]},' for name, _ in REGIONS]
    head.append("}")
    body = _start_pre() + _start_sort() + _residual()
    for j in range(6):
        body += _step(j)
    return "\n".join([*head, *body, ""])


if __name__ == "__main__":
    TARGET.write_text(source())
    sys.stdout.write(f"wrote {TARGET} ({source().count(chr(10))} lines)\n")
