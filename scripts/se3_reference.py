#!/usr/bin/env python3
"""Reference values for SE(3) (tests/math/se3.rs), computed with SciPy independently of the Rust
code: the true exponential map as the 4x4 matrix exponential scipy.linalg.expm of the se(3)
matrix [hat(omega) rho; 0 0], its logarithm as scipy.linalg.logm of the result, and the
lecture's map [expm(hat(omega)) t; 0 1] for the same six numbers.

Cases (rho, omega) include the curated hard ones: omega = 0, |omega| = 1e-5, a translation
along the axis (where both maps agree), one across it, |omega| near pi and exactly pi (logm's
principal branch is ambiguous there, so no log is stored), and generic ones from a fixed seed.

Writes tests/data/se3_reference.json.
Run: python3 scripts/se3_reference.py   (needs numpy and scipy)
"""

import json
import math
import os

import numpy as np
from scipy.linalg import expm, logm


def hat(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def se3_hat(rho, omega):
    m = np.zeros((4, 4))
    m[:3, :3] = hat(omega)
    m[:3, 3] = rho
    return m


def main():
    rng = np.random.default_rng(12)
    cases = [
        ("identity", [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
        ("pure translation", [0.7, -1.2, 0.4], [0.0, 0.0, 0.0]),
        ("tiny rotation 1e-5", [0.3, 0.2, -0.5], [1e-5, -2e-5, 0.5e-5]),
        ("along the axis", [0.6, -1.2, 1.8], [0.3, -0.6, 0.9]),
        ("across the axis", [1.0, 0.5, 0.0], [0.0, 0.0, 2.0943951023931953]),
        ("near pi", [0.2, -0.4, 1.1], list(np.array([1.0, 2.0, -2.0]) / 3.0 * (math.pi - 1e-6))),
        ("exactly pi about z", [1.0, 0.0, 0.5], [0.0, 0.0, math.pi]),
    ]
    for k in range(8):
        omega = rng.normal(size=3)
        omega *= rng.uniform(0.1, 3.0) / np.linalg.norm(omega)
        cases.append((f"random {k}", list(rng.uniform(-2, 2, size=3)), list(omega)))
    out = []
    for name, rho, omega in cases:
        rho, omega = np.array(rho, float), np.array(omega, float)
        exp = expm(se3_hat(rho, omega))
        lecture = np.eye(4)
        lecture[:3, :3] = expm(hat(omega))
        lecture[:3, 3] = rho
        entry = {
            "name": name,
            "rho": rho.tolist(),
            "omega": omega.tolist(),
            "exp": exp.tolist(),
            "lecture": lecture.tolist(),
        }
        if np.linalg.norm(omega) < math.pi - 1e-7:
            log = np.real(logm(exp))
            entry["log"] = {"rho": log[:3, 3].tolist(), "omega": [log[2, 1], log[0, 2], log[1, 0]]}
        out.append(entry)
    path = os.path.join(os.path.dirname(__file__), "..", "tests", "data", "se3_reference.json")
    with open(path, "w") as f:
        json.dump({"generator": "scripts/se3_reference.py", "cases": out}, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
