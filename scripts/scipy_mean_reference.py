#!/usr/bin/env python3
"""Reference rotation means for tests/math/average.rs, computed independently of the Rust code.

Draws seeded noisy samples of a rotation (numpy), then computes every mean of
src/so3/average.rs with SciPy and numpy:

  markley     scipy.spatial.transform.Rotation.mean (the chordal L2 / quaternion eigenvector mean)
  matrix      numpy SVD projection of the weighted matrix sum (same minimiser as markley)
  euler       mean of Rotation.as_euler('XYZ') (intrinsic X-Y-Z = Rx Ry Rz), back with from_euler
  axis-angle  exp of the mean of Rotation.as_rotvec
  quaternion  normalised weighted sum of as_quat, signs aligned to the first sample
  karcher     Manton's iteration r = sum w_i log(R^T R_i), R <- R exp(r), with SciPy's exp/log
  median      Weiszfeld's iteration on SO(3) (Hartley et al. 2011), with SciPy's exp/log

and writes samples, weights and means (3x3 row-major) to tests/data/scipy_mean_reference.json.

Run: python3 scripts/scipy_mean_reference.py   (needs numpy and scipy >= 1.11)
"""

import json
import pathlib

import numpy as np
from scipy.spatial.transform import Rotation

OUT = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data" / "scipy_mean_reference.json"


def draw(rng, truth, n, sigma, outliers):
    """truth * exp(eps), eps ~ N(0, sigma^2 I); `outliers` of them uniform on SO(3)."""
    eps = rng.normal(0.0, sigma, size=(n, 3))
    samples = truth * Rotation.from_rotvec(eps)
    mats = samples.as_matrix()
    if outliers:
        idx = rng.choice(n, size=outliers, replace=False)
        mats[idx] = Rotation.random(outliers, random_state=rng).as_matrix()
    return Rotation.from_matrix(mats)


def project(m):
    u, _, vt = np.linalg.svd(m)
    d = np.diag([1.0, 1.0, np.sign(np.linalg.det(u @ vt))])
    return u @ d @ vt


def karcher(samples, w):
    r = Rotation.from_matrix(project(np.einsum("i,ijk->jk", w, samples.as_matrix())))
    for _ in range(1000):
        step = np.einsum("i,ij->j", w, (r.inv() * samples).as_rotvec())
        if np.linalg.norm(step) < 1e-15:
            return r
        r = r * Rotation.from_rotvec(step)
    raise RuntimeError("Karcher mean did not converge")


def median(samples, w):
    r = Rotation.from_matrix(project(np.einsum("i,ijk->jk", w, samples.as_matrix())))
    for _ in range(20000):
        v = (r.inv() * samples).as_rotvec()
        d = np.linalg.norm(v, axis=1)
        if np.any(d < 1e-12):
            raise RuntimeError("an iterate hit a sample; choose another seed")
        step = np.einsum("i,ij->j", w / d, v) / np.sum(w / d)
        if np.linalg.norm(step) < 1e-14:
            return r
        r = r * Rotation.from_rotvec(step)
    raise RuntimeError("median did not converge")


def quaternion_mean(samples, w):
    q = samples.as_quat()  # x, y, z, w
    q = q * np.sign(q @ q[0])[:, None]
    s = np.einsum("i,ij->j", w, q)
    return Rotation.from_quat(s / np.linalg.norm(s))


def means(samples, weights):
    n = len(samples)
    w = np.full(n, 1.0 / n) if weights is None else np.asarray(weights) / np.sum(weights)
    return {
        "markley": samples.mean(weights=weights).as_matrix(),
        "matrix": project(np.einsum("i,ijk->jk", w, samples.as_matrix())),
        "euler": Rotation.from_euler("XYZ", np.einsum("i,ij->j", w, samples.as_euler("XYZ"))).as_matrix(),
        "axis-angle": Rotation.from_rotvec(np.einsum("i,ij->j", w, samples.as_rotvec())).as_matrix(),
        "quaternion": quaternion_mean(samples, w).as_matrix(),
        "karcher": karcher(samples, w).as_matrix(),
        "median": median(samples, w).as_matrix(),
    }


def case(name, rng, truth, n, sigma_deg, outliers=0, weighted=False):
    samples = draw(rng, truth, n, np.radians(sigma_deg), outliers)
    weights = rng.uniform(0.1, 2.0, size=n).tolist() if weighted else None
    return {
        "name": name,
        "truth": truth.as_matrix().tolist(),
        "sigma_degrees": sigma_deg,
        "samples": samples.as_matrix().tolist(),
        "weights": weights,
        "means": {k: v.tolist() for k, v in means(samples, weights).items()},
    }


def main():
    rng = np.random.default_rng(20261213)
    cases = [
        case("moderate", rng, Rotation.from_euler("XYZ", [30, -20, 50], degrees=True), 25, 15.0),
        case("weighted", rng, Rotation.from_euler("XYZ", [-60, 35, 120], degrees=True), 25, 15.0,
             weighted=True),
        case("near_pi", rng, Rotation.from_rotvec(np.radians(170) * np.array([1, 2, 3]) / np.sqrt(14)),
             20, 10.0),
        case("outliers", rng, Rotation.from_euler("XYZ", [10, 70, -40], degrees=True), 30, 5.0,
             outliers=9),
    ]
    import scipy
    doc = {
        "generator": "scripts/scipy_mean_reference.py",
        "scipy": scipy.__version__,
        "numpy": np.__version__,
        "cases": cases,
    }
    OUT.write_text(json.dumps(doc, indent=1) + "\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
