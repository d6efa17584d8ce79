#!/usr/bin/env python3
"""Reference values for so3anim's interpolation comparison from an independent implementation:
scipy.spatial.transform (Rotation, Slerp), numpy's SVD and scipy.optimize.

Writes tests/data/scipy_interp_reference.json, which tests/so3_reference.rs compares against.
For each pair of end rotations and each method (slerp, euler, axis-angle, matrix, nlerp) at a
few values of lambda:

- the rotation R(lambda), built from the method's definition with SciPy and numpy only;
- the angular speed, a central difference of R with h = 1e-6 (|log(R(l-h)^T R(l+h))| / 2h);
- distance_to_geodesic = min over mu in [0, 1] of |R(lambda)^-1 SLERP(mu)| by a grid of 4001
  values of mu refined with scipy.optimize.minimize_scalar (bounded), and that mu (mu_star);
- distance_to_slerp_at_same_lambda = |R(lambda)^-1 SLERP(lambda)|;
- the rotation vector (the angle-axis ball) and a quaternion continuous along the path: SciPy's
  quaternions on a grid of 20001 values of lambda, each negated if needed to agree with the one
  before, starting from the canonical one of R1 (w >= 0).

    /tmp/so3peers/bin/python scripts/scipy_interp_reference.py

Conventions as the crate: Euler "XYZ" (intrinsic, R = Rx Ry Rz), degrees where typed; linear
interpolation (1 - l) X1 + l X2; quaternions (w, x, y, z); matrices row-major nested lists.
"""

import json
import pathlib

import numpy as np
import scipy
from scipy.optimize import minimize_scalar
from scipy.spatial.transform import Rotation, Slerp

OUT = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data" / "scipy_interp_reference.json"
LAMBDAS = [0.0, 0.1, 0.25, 0.37, 0.5, 0.63, 0.8, 1.0]
SPEED_STEP = 1e-6


def euler(deg):
    return Rotation.from_euler("XYZ", deg, degrees=True)


def axis_angle(axis, deg):
    axis = np.asarray(axis, float)
    return Rotation.from_rotvec(axis / np.linalg.norm(axis) * np.radians(deg))


def nearest_rotation(m):
    u, _, vt = np.linalg.svd(m)
    d = np.sign(np.linalg.det(u @ vt))
    return Rotation.from_matrix(u @ np.diag([1.0, 1.0, d]) @ vt)


def curves(r1, r2, typed):
    """The methods as functions of lambda (valid a little outside [0, 1] for the differences)."""
    relative = (r1.inv() * r2).as_rotvec()
    e1 = np.radians(typed[0]) if typed[0] is not None else r1.as_euler("XYZ")
    e2 = np.radians(typed[1]) if typed[1] is not None else r2.as_euler("XYZ")
    w1, w2 = r1.as_rotvec(), r2.as_rotvec()
    m1, m2 = r1.as_matrix(), r2.as_matrix()
    q1 = r1.as_quat(canonical=True, scalar_first=True)
    q2 = r2.as_quat(scalar_first=True)
    if q1 @ q2 < 0:
        q2 = -q2

    def nlerp(l):
        q = (1 - l) * q1 + l * q2
        return Rotation.from_quat(q / np.linalg.norm(q), scalar_first=True)

    return {
        "slerp": lambda l: r1 * Rotation.from_rotvec(l * relative),
        "euler": lambda l: Rotation.from_euler("XYZ", (1 - l) * e1 + l * e2),
        "axis-angle": lambda l: Rotation.from_rotvec((1 - l) * w1 + l * w2),
        "matrix": lambda l: nearest_rotation((1 - l) * m1 + l * m2),
        "nlerp": nlerp,
    }, (np.degrees(e1).tolist(), np.degrees(e2).tolist())


def closest_on_segment(slerp, r):
    def d(mu):
        return (r.inv() * slerp(mu)).magnitude()

    grid = np.linspace(0.0, 1.0, 4001)
    k = int(np.argmin([d(mu) for mu in grid]))
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    best = minimize_scalar(d, bounds=(lo, hi), method="bounded", options={"xatol": 1e-13})
    candidates = [(d(grid[k]), grid[k]), (best.fun, best.x), (d(0.0), 0.0), (d(1.0), 1.0)]
    distance, mu = min(candidates)
    return float(distance), float(mu)


def continuous_quaternions(curve, lambdas):
    grid = np.linspace(0.0, 1.0, 20001)
    wanted = {l: None for l in lambdas}
    previous = curve(0.0).as_quat(canonical=True, scalar_first=True)
    for l in grid:
        q = curve(l).as_quat(scalar_first=True)
        if q @ previous < 0:
            q = -q
        previous = q
        for target in wanted:
            if wanted[target] is None and abs(l - target) < 1e-12:
                wanted[target] = q.tolist()
    return [wanted[l] for l in lambdas]


def case(name, r1, r2, typed):
    methods, (e1, e2) = curves(r1, r2, typed)
    slerp_check = Slerp([0.0, 1.0], Rotation.concatenate([r1, r2]))
    out = {"name": name, "from": r1.as_matrix().tolist(), "to": r2.as_matrix().tolist(),
           "typed_euler_deg": list(typed), "euler_deg": [e1, e2], "lambdas": LAMBDAS, "methods": {}}
    for method, curve in methods.items():
        rows = {"rotations": [], "angular_speed": [], "distance_to_geodesic": [], "mu_star": [],
                "distance_to_slerp_at_same_lambda": [], "rotvec": []}
        for l in LAMBDAS:
            r = curve(l)
            if method == "slerp":
                # Two independent routes to SLERP agree before anything is stored.
                assert (r.inv() * slerp_check(l)).magnitude() < 1e-12
            h = SPEED_STEP
            speed = (curve(l - h).inv() * curve(l + h)).magnitude() / (2 * h)
            distance, mu = closest_on_segment(methods["slerp"], r)
            rows["rotations"].append(r.as_matrix().tolist())
            rows["angular_speed"].append(float(speed))
            rows["distance_to_geodesic"].append(distance)
            rows["mu_star"].append(mu)
            rows["distance_to_slerp_at_same_lambda"].append(float((r.inv() * methods["slerp"](l)).magnitude()))
            rows["rotvec"].append(r.as_rotvec().tolist())
        rows["quaternion"] = continuous_quaternions(curve, LAMBDAS)
        out["methods"][method] = rows
    return out


def main():
    rng = np.random.default_rng(20261215)
    cases = [
        case("gallery", euler([120, 20, 60]), euler([-100, -30, -120]), ([120, 20, 60], [-100, -30, -120])),
        case("golden", euler([10, 20, 30]), euler([150, -60, 120]), ([10, 20, 30], [150, -60, 120])),
        case("typed beta 60 to 120", euler([0, 60, 0]), euler([0, 120, 0]), ([0, 60, 0], [0, 120, 0])),
        case("typed to gimbal lock", euler([0, 0, 0]), euler([45, 90, 45]), ([0, 0, 0], [45, 90, 45])),
        case("near a half turn", Rotation.identity(), axis_angle([1, 1, 0], 179), ([0, 0, 0], None)),
        case("typed to canonical", euler([10, 0, 0]), axis_angle([0, 1, 0], 120), ([10, 0, 0], None)),
        case("random", Rotation.from_rotvec(rng.normal(size=3)), Rotation.from_rotvec(rng.normal(size=3)),
             (None, None)),
    ]
    data = {"generator": "scripts/scipy_interp_reference.py", "scipy_version": scipy.__version__,
            "numpy_version": np.__version__, "speed_step": SPEED_STEP, "cases": cases}
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(data, indent=1) + "\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
