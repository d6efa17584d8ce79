#!/usr/bin/env python3
"""Reference values for so3anim's rotation code from an independent implementation,
scipy.spatial.transform (Rotation, Slerp, RigidTransform).

Writes tests/data/scipy_reference.json, which tests/so3_reference.rs compares against to 1e-12.

    python3 -m venv /tmp/scipyenv && /tmp/scipyenv/bin/pip install -q numpy scipy
    /tmp/scipyenv/bin/python scripts/scipy_reference.py

Conventions match the crate: Euler "XYZ" (intrinsic, R = Rx(a) Ry(b) Rz(g)), radians;
quaternions (w, x, y, z); matrices as row-major nested lists. Deterministic (fixed seed).
"""

import json
import pathlib
import warnings

import numpy as np
import scipy
from scipy.spatial.transform import RigidTransform, Rotation, Slerp

OUT = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data" / "scipy_reference.json"
rng = np.random.default_rng(20261213)


def random_rotvec(max_angle=np.pi):
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    return axis * rng.uniform(0.0, max_angle)


def mat(r):
    return r.as_matrix().tolist()


def euler_cases():
    angles = [rng.uniform([-np.pi, -np.pi / 2, -np.pi], [np.pi, np.pi / 2, np.pi]).tolist() for _ in range(40)]
    # Near and at gimbal lock (beta = +-90 deg).
    for beta in [np.pi / 2, -np.pi / 2, np.pi / 2 - 1e-6, -np.pi / 2 + 1e-6, 1.2, -0.4]:
        angles.append([0.7, beta, -0.3])
    cases = []
    for a in angles:
        r = Rotation.from_euler("XYZ", a)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # SciPy warns at gimbal lock and sets gamma = 0
            back = r.as_euler("XYZ")
        cases.append({"angles": a, "matrix": mat(r), "as_euler": back.tolist(),
                      "gimbal_locked": bool(abs(abs(a[1]) - np.pi / 2) < 1e-12)})
    return cases


def rotvec_cases():
    vectors = [random_rotvec().tolist() for _ in range(40)]
    # Sophus-style hard cases, away from the exact half turn where the sign is a convention.
    axis = np.array([0.36, -0.48, 0.8])
    for angle in [0.0, 1e-12, 1e-9, 1e-5, 1e-3, 1.0, 2.0, np.pi - 1e-3, np.pi - 1e-6, np.pi - 1e-9]:
        vectors.append((axis * angle).tolist())
    return [{"rotvec": w, "matrix": mat(Rotation.from_rotvec(w)),
             "as_rotvec": Rotation.from_rotvec(w).as_rotvec().tolist()} for w in vectors]


def matrix_log_cases():
    """Rotations given as matrices (including large random angles and near pi) and their rotvec."""
    cases = []
    for _ in range(30):
        r = Rotation.from_rotvec(random_rotvec(3 * np.pi))
        cases.append({"matrix": mat(r), "as_rotvec": r.as_rotvec().tolist(),
                      "as_quat_wxyz": r.as_quat(canonical=True, scalar_first=True).tolist()})
    return cases


def slerp_cases():
    cases = []
    pairs = [(random_rotvec(), random_rotvec()) for _ in range(10)]
    pairs.append(([0.1, 0.2, 0.3], [0.1, 0.2, 0.3 + 1e-7]))  # nearly equal
    axis = np.array([2.0, -1.0, 2.0]) / 3.0
    pairs.append(([0.0, 0.0, 0.0], (axis * (np.pi - 1e-6)).tolist()))  # nearly opposite
    lambdas = [0.0, 0.1, 0.25, 0.5, 0.8, 1.0]
    for w1, w2 in pairs:
        key = Rotation.from_rotvec([w1, w2])
        slerp = Slerp([0.0, 1.0], key)
        cases.append({"from": mat(key[0]), "to": mat(key[1]), "lambdas": lambdas,
                      "rotations": [mat(slerp(l)) for l in lambdas]})
    return cases


def projection_cases():
    """Nearest rotations by numpy's SVD with the determinant fix, cross-checked with
    Rotation.from_matrix where SciPy accepts the matrix (it refuses det <= 0)."""
    cases = []
    reflect = np.diag([1.0, 1.0, -1.0])
    for scale, flip in [(1e-3, False), (1e-1, False), (0.5, False), (0.2, True)]:
        for _ in range(5):
            base = Rotation.from_rotvec(random_rotvec()).as_matrix()
            m = (base @ reflect if flip else base) + scale * rng.normal(size=(3, 3))
            u, s, vt = np.linalg.svd(m)
            d = np.sign(np.linalg.det(u @ vt))
            svd_projection = u @ np.diag([1.0, 1.0, d]) @ vt
            if np.linalg.det(m) > 0:
                # Two independent routes to argmin ||M - R||_F must agree before we store them.
                assert np.abs(svd_projection - Rotation.from_matrix(m).as_matrix()).max() < 1e-12
            cases.append({"matrix": m.tolist(), "projection": svd_projection.tolist(),
                          "singular_values": s.tolist(), "determinant": float(np.linalg.det(m))})
    return cases


def se3_cases():
    cases = []
    for _ in range(10):
        xi = np.concatenate([random_rotvec(), rng.normal(size=3)])
        t = RigidTransform.from_exp_coords(xi)
        cases.append({"omega": xi[:3].tolist(), "rho": xi[3:].tolist(),
                      "matrix": t.as_matrix().tolist(), "as_exp_coords": t.as_exp_coords().tolist()})
    return cases


def mean_cases():
    """SciPy's Rotation.mean (the chordal L2 / quaternion eigenvector mean), for averaging tests."""
    cases = []
    for spread in [0.1, 0.5]:
        center = Rotation.from_rotvec(random_rotvec())
        samples = center * Rotation.from_rotvec(rng.normal(scale=spread, size=(8, 3)))
        weights = rng.uniform(0.5, 2.0, size=8)
        cases.append({"samples": [m.tolist() for m in samples.as_matrix()], "weights": weights.tolist(),
                      "mean": mat(samples.mean()), "weighted_mean": mat(samples.mean(weights=weights))})
    return cases


def main():
    data = {
        "generator": "scripts/scipy_reference.py",
        "scipy_version": scipy.__version__,
        "numpy_version": np.__version__,
        "euler_xyz": euler_cases(),
        "rotvec": rotvec_cases(),
        "matrix_log": matrix_log_cases(),
        "slerp": slerp_cases(),
        "projection": projection_cases(),
        "se3_exp": se3_cases(),
        "mean": mean_cases(),
    }
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(data, indent=1) + "\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
