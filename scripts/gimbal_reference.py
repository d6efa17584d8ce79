#!/usr/bin/env python3
"""Reference values for the gimbal mode (tests/math/euler_rate.rs, tests/scenes/gimbal.rs),
computed with SciPy and numpy independently of the Rust code.

For R = Rx(a) Ry(b) Rz(g) (SciPy's intrinsic "XYZ") and a list of angle triples:

  rate_map            E, the map from (a', b', g') to the space angular velocity w (R' R^T = hat(w)),
                      by central differences of Rotation.from_euler("XYZ") (w = vee(R' R^T), one
                      column per angle): the definition, not the closed form
  ring_axes           E's columns built from SciPy rotations instead: x, Rx(a) y, Rx(a) Ry(b) z
  singular_values     numpy.linalg.svd of ring_axes as a matrix, descending
  rotation            Rotation.from_euler("XYZ").as_matrix(), row-major

The triples include the same beta with different alpha and gamma (the singular values depend on
beta only), the exact locks beta = +-90 deg, near-locks and beta beyond 90 deg.

Also:
  one_rotation_triples  (45, 90, 45), (90, 90, 0), (0, 90, 90): their matrices and the largest
                        pairwise geodesic angle (Rotation.inv() * Rotation).magnitude()
  lost_dof              at beta = +90 deg, (a + d, b, g - d); at beta = -90 deg, (a + d, b, g + d):
                        the geodesic angle to (a, b, g) (zero) and, away from the lock, its size
  topology              (170, 0, 0) and (-170, 0, 0): the geodesic angle between them (20 deg)
                        and the angle a linear Euler path turns (|a2 - a1| = 340 deg, as the
                        integral of |w| over the path by SciPy differences)

Writes tests/data/gimbal_reference.json.
Run: python3 scripts/gimbal_reference.py   (needs numpy and scipy >= 1.11)
"""

import json
import pathlib

import numpy as np
from scipy.spatial.transform import Rotation

OUT = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data" / "gimbal_reference.json"


def rot(deg):
    return Rotation.from_euler("XYZ", deg, degrees=True)


def vee(m):
    return np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]]) / 2.0


def rate_map_by_differences(deg):
    """Columns vee(dR/d(angle_k) R^T), angles in radians, by central differences (h = 1e-6 rad)."""
    h = np.degrees(1e-6)
    r = rot(deg).as_matrix()
    cols = []
    for k in range(3):
        plus = np.array(deg, float)
        minus = np.array(deg, float)
        plus[k] += h
        minus[k] -= h
        d = (rot(plus).as_matrix() - rot(minus).as_matrix()) / 2e-6
        cols.append(vee(d @ r.T))
    return np.column_stack(cols)


def ring_axes(deg):
    a, b, _ = deg
    outer = np.array([1.0, 0.0, 0.0])
    middle = Rotation.from_euler("x", a, degrees=True).apply([0.0, 1.0, 0.0])
    inner = Rotation.from_euler("XY", [a, b], degrees=True).apply([0.0, 0.0, 1.0])
    return np.column_stack([outer, middle, inner])


def main():
    triples = [
        [0.0, 0.0, 0.0],
        [30.0, 0.0, -50.0],
        [30.0, 45.0, 20.0],
        [-120.0, 45.0, 75.0],
        [170.0, 45.0, -10.0],
        [10.0, -45.0, 20.0],
        [10.0, 60.0, 20.0],
        [10.0, 89.0, 20.0],
        [10.0, 89.999, 20.0],
        [10.0, 90.0, 20.0],
        [-75.0, 90.0, 140.0],
        [10.0, -90.0, 20.0],
        [10.0, -89.9, 20.0],
        [10.0, 120.0, 20.0],
        [10.0, 178.0, 20.0],
        [45.0, 90.0, 45.0],
    ]
    cases = []
    for deg in triples:
        axes = ring_axes(deg)
        cases.append(
            {
                "euler_deg": deg,
                "rate_map_by_differences": rate_map_by_differences(deg).tolist(),
                "ring_axes": axes.tolist(),
                "singular_values": np.linalg.svd(axes, compute_uv=False).tolist(),
                "rotation": rot(deg).as_matrix().tolist(),
            }
        )

    one = [[45.0, 90.0, 45.0], [90.0, 90.0, 0.0], [0.0, 90.0, 90.0]]
    rs = [rot(t) for t in one]
    spread = max((rs[i].inv() * rs[j]).magnitude() for i in range(3) for j in range(3))

    lost = []
    for a, b, g, d in [(20.0, 90.0, 40.0, 30.0), (20.0, -90.0, 40.0, 30.0), (20.0, 60.0, 40.0, 30.0)]:
        sign = -1.0 if np.sin(np.radians(b)) >= 0 else 1.0
        moved = rot([a + d, b, g + sign * d])
        lost.append(
            {
                "euler_deg": [a, b, g],
                "delta_deg": d,
                "moved_euler_deg": [a + d, b, g + sign * d],
                "angle_moved_deg": float(np.degrees((rot([a, b, g]).inv() * moved).magnitude())),
                "alpha_ghost": rot([a + d, b, g]).as_matrix().tolist(),
                "gamma_ghost": rot([a, b, g - sign * d]).as_matrix().tolist(),
                "ghosts_apart_deg": float(
                    np.degrees((rot([a + d, b, g]).inv() * rot([a, b, g - sign * d])).magnitude())
                ),
            }
        )

    start, end = [170.0, 0.0, 0.0], [-170.0, 0.0, 0.0]
    n = 2000
    lam = np.linspace(0.0, 1.0, n + 1)
    path = [rot((1 - l) * np.array(start) + l * np.array(end)) for l in lam]
    turned = sum((path[k].inv() * path[k + 1]).magnitude() for k in range(n))

    out = {
        "generator": "scripts/gimbal_reference.py (SciPy Rotation 'XYZ', numpy.linalg.svd)",
        "cases": cases,
        "one_rotation_triples": {
            "triples_deg": one,
            "rotations": [r.as_matrix().tolist() for r in rs],
            "largest_pairwise_angle_deg": float(np.degrees(spread)),
        },
        "lost_dof": lost,
        "topology": {
            "from_deg": start,
            "to_deg": end,
            "geodesic_angle_deg": float(np.degrees((rot(start).inv() * rot(end)).magnitude())),
            "euler_path_turned_deg": float(np.degrees(turned)),
        },
    }
    OUT.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
