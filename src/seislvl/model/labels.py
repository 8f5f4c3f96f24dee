"""Labels of the eigenmodes: which body moves and how (Sect. 4.2, Fig. 11).

A mode is named after the body holding most of its kinetic energy and the kind of motion
there (horizontal, vertical, tilt, yaw): "platform horizontal translation, azimuth 37 deg",
"platform rocking about X", "leg 2 vertical".  An axis is named (``X``, ``Y``) only when the
motion is within :data:`AXIS_TOL_DEG` of it; a degenerate pair's axis, a convention, is named
"degenerate pair".
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["AXIS_TOL_DEG", "mode_labels"]

#: A mode within this of X or Y is labelled by the axis [deg].
AXIS_TOL_DEG = 1.0

_KINDS = {"ux": 0, "uy": 0, "uz": 1, "rx": 2, "ry": 2, "rz": 3}
_KIND_NAMES = ("horizontal", "vertical", "tilt", "yaw")


@functools.lru_cache(maxsize=8)
def _dof_groups(names: tuple[str, ...]) -> tuple[tuple[str, ...], NDArray[np.float64], dict]:
    """Bodies, a (bodies x 4 kinds, n_dof) grouping matrix and each DOF's index by name."""
    bodies = tuple(dict.fromkeys(name.split()[0] for name in names))
    group = np.zeros((4 * len(bodies), len(names)))
    for j, name in enumerate(names):
        body, comp = name.split()
        group[4 * bodies.index(body) + _KINDS[comp], j] = 1.0
    return bodies, group, {name: j for j, name in enumerate(names)}


def mode_labels(
    names: tuple[str, ...], energy: NDArray, phi: NDArray, degenerate: NDArray
) -> tuple[str, ...]:
    """One label per mode from where its kinetic energy sits (see the module docstring);
    ``degenerate`` modes' horizontal axis is named "degenerate pair"."""
    bodies, group, index = _dof_groups(names)
    n = energy.shape[1]
    e = (group @ energy).reshape(len(bodies), 4, n)  # (body, kind, mode)
    body_of = np.argmax(e.sum(axis=1), axis=0)
    kind_of = np.argmax(e[body_of, :, np.arange(n)], axis=1)

    def axis(a: str, b: str) -> list[str]:
        """'X', 'Y', 'azimuth N deg' or 'degenerate' of the horizontal vector (phi[a],
        phi[b])."""
        ja, jb = index.get(f"platform {a}"), index.get(f"platform {b}")
        if ja is None or jb is None:
            return ["X" if jb is None else "Y"] * n
        out = []
        for k, (x, y) in enumerate(zip(phi[ja].tolist(), phi[jb].tolist(), strict=True)):
            az = math.degrees(math.atan2(y, x)) % 180.0
            if degenerate[k]:
                out.append("degenerate pair")
            elif min(az, 180.0 - az) <= AXIS_TOL_DEG:
                out.append("X")
            elif abs(az - 90.0) <= AXIS_TOL_DEG:
                out.append("Y")
            else:
                out.append(f"azimuth {az:.0f} deg")
        return out

    trans, rock = axis("ux", "uy"), axis("rx", "ry")
    labels = []
    for mode, (b, kind) in enumerate(zip(body_of.tolist(), kind_of.tolist(), strict=True)):
        body = bodies[b]
        if body != "platform":
            labels.append(f"{body[:3]} {body[3:]} {_KIND_NAMES[kind]}")
        elif kind == 0:
            t = trans[mode]
            labels.append(
                f"platform translation {t}"
                if len(t) == 1
                else f"platform horizontal translation, {t}"
            )
        elif kind == 1:
            labels.append("platform translation Z")
        elif kind == 2:
            r = rock[mode]
            labels.append(
                f"platform rocking about {r}" if len(r) == 1 else f"platform rocking, axis {r}"
            )
        else:
            labels.append("platform yaw")
    return tuple(labels)
