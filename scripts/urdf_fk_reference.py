#!/usr/bin/env python3
"""Reference forward kinematics and tip Jacobians of the URDF test arms, computed independently of
the Rust code, for tests/chain_urdf.rs.

The URDF is read with xml.etree (not urdf-rs), the chain from the base link to the tip link is
found from the parent/child tags, and every link frame is the product URDF defines,

    T_child = T_parent @ Origin(xyz, rpy) @ Motion(q),   R(rpy) = Rz(yaw) Ry(pitch) Rx(roll)

(Motion: a rotation by q about the axis for revolute/continuous joints, a translation q * axis for
prismatic ones, the identity for fixed ones), with numpy 4x4 matrices and SciPy's Rotation for the
axis-angle rotations. For the two real arms the tip pose is also checked against ikpy's own forward
kinematics (a third implementation) before anything is written.

The Jacobian is the tip's 6 x n Jacobian by central differences (h = 1e-6) of this forward
kinematics: rows 0-2 d p_tip / d q_j (world), rows 3-5 the tip rotation in its own frame,
(log(R(q)^T R(q + h e_j)) - log(R(q)^T R(q - h e_j))) / 2h, which is so3anim's convention.

Writes tests/data/urdf_fk_reference.json. Run with the peers' Python (numpy, scipy, ikpy):

    /tmp/so3peers/bin/python scripts/urdf_fk_reference.py
"""

import json
import pathlib
import warnings
import xml.etree.ElementTree as ET

import numpy as np
from scipy.spatial.transform import Rotation

ROOT = pathlib.Path(__file__).resolve().parent.parent
ROBOTS = ROOT / "tests" / "data" / "robots"
OUT = ROOT / "tests" / "data" / "urdf_fk_reference.json"
CASES = 12
H = 1e-6


def floats(text, default):
    return np.array([float(v) for v in text.split()]) if text is not None else np.array(default, float)


def rpy_matrix(rpy):
    roll, pitch, yaw = rpy
    return (
        Rotation.from_rotvec([0, 0, yaw]).as_matrix()
        @ Rotation.from_rotvec([0, pitch, 0]).as_matrix()
        @ Rotation.from_rotvec([roll, 0, 0]).as_matrix()
    )


def load(path, base=None, tip=None):
    """The joints from base to tip as dicts (name, type, xyz, rpy, axis, limits)."""
    robot = ET.parse(path).getroot()
    joints = {}
    parent_of = {}
    for j in robot.findall("joint"):
        origin = j.find("origin")
        axis = j.find("axis")
        limit = j.find("limit")
        joint = {
            "name": j.get("name"),
            "type": j.get("type"),
            "parent": j.find("parent").get("link"),
            "child": j.find("child").get("link"),
            "xyz": floats(origin.get("xyz") if origin is not None else None, [0, 0, 0]),
            "rpy": floats(origin.get("rpy") if origin is not None else None, [0, 0, 0]),
            "axis": floats(axis.get("xyz") if axis is not None else None, [1, 0, 0]),
            "limits": (float(limit.get("lower", 0)), float(limit.get("upper", 0))) if limit is not None else None,
        }
        joints[joint["child"]] = joint
        parent_of[joint["child"]] = joint["parent"]
    links = [l.get("name") for l in robot.findall("link")]
    root = next(l for l in links if l not in parent_of)
    base = base or root

    def depth(link):
        d = 0
        while link != base:
            if link not in parent_of:
                return -1
            link = parent_of[link]
            d += 1
        return d

    if tip is None:
        tip = max(links, key=lambda l: (depth(l), -links.index(l)))
    path = []
    link = tip
    while link != base:
        path.append(joints[link])
        link = parent_of[link]
    return base, tip, path[::-1]


def motion(joint, q):
    m = np.eye(4)
    if joint["type"] == "fixed":
        return m
    axis = joint["axis"] / np.linalg.norm(joint["axis"])
    if joint["type"] in ("revolute", "continuous"):
        m[:3, :3] = Rotation.from_rotvec(axis * q).as_matrix()
    elif joint["type"] == "prismatic":
        m[:3, 3] = axis * q
    return m


def forward(path, values):
    """World frames of every joint origin (before its motion) and every child link, and the tip."""
    t = np.eye(4)
    origins, links = [], []
    it = iter(values)
    for joint in path:
        o = np.eye(4)
        o[:3, :3] = rpy_matrix(joint["rpy"])
        o[:3, 3] = joint["xyz"]
        t = t @ o
        origins.append(t[:3, 3].copy())
        q = next(it) if joint["type"] != "fixed" else 0.0
        t = t @ motion(joint, q)
        links.append(t.copy())
    return origins, links, t


def jacobian(path, values):
    _, _, tip = forward(path, values)
    n = len(values)
    jac = np.zeros((6, n))
    for k in range(n):
        plus, minus = np.array(values, float), np.array(values, float)
        plus[k] += H
        minus[k] -= H
        tp, tm = forward(path, plus)[2], forward(path, minus)[2]
        jac[:3, k] = (tp[:3, 3] - tm[:3, 3]) / (2 * H)
        rp = Rotation.from_matrix(tip[:3, :3].T @ tp[:3, :3]).as_rotvec()
        rm = Rotation.from_matrix(tip[:3, :3].T @ tm[:3, :3]).as_rotvec()
        jac[3:, k] = (rp - rm) / (2 * H)
    return jac


def sample(path, rng):
    values = []
    for joint in path:
        if joint["type"] == "fixed":
            continue
        lo, hi = joint["limits"] if joint["type"] != "continuous" else (-np.pi, np.pi)
        values.append(rng.uniform(lo, hi))
    return values


def ikpy_tip(path_file, values):
    """ikpy's forward kinematics of the default chain (root to deepest link), all movable joints."""
    from ikpy.chain import Chain

    robot = ET.parse(path_file).getroot()
    children = {j.find("child").get("link") for j in robot.iter("joint")}
    root = next(l.get("name") for l in robot.iter("link") if l.get("name") not in children)
    chain = Chain.from_urdf_file(str(path_file), base_elements=[root])
    mask = [l.joint_type != "fixed" for l in chain.links]
    q = np.zeros(len(chain.links))
    it = iter(values)
    for i, m in enumerate(mask):
        if m:
            q[i] = next(it)
    return chain.forward_kinematics(q)


def main():
    warnings.filterwarnings("ignore")  # ikpy's notes on fixed joints with an axis
    rng = np.random.default_rng(20260514)
    specs = [
        ("lbr_iiwa_14_r820.urdf", None, None, True),
        ("lbr_iiwa_14_r820.urdf", "link_2", "link_6", False),
        ("puma560_robot.urdf", None, None, True),
        ("slider_arm.urdf", None, None, False),
        ("slider_arm.urdf", None, "camera", False),
    ]
    robots = []
    for name, base, tip, check_ikpy in specs:
        file = ROBOTS / name
        base, tip, path = load(file, base, tip)
        cases = []
        for c in range(CASES):
            values = [0.0 if j["type"] != "prismatic" else min(max(0.0, j["limits"][0]), j["limits"][1])
                      for j in path if j["type"] != "fixed"] if c == 0 else sample(path, rng)
            origins, links, t = forward(path, values)
            if check_ikpy:
                ref = ikpy_tip(file, values)
                assert np.abs(ref - t).max() < 1e-12, (name, np.abs(ref - t).max())
            cases.append({
                "joint_values": values,
                "joint_origins": [o.tolist() for o in origins],
                "link_rotations": [l[:3, :3].tolist() for l in links],
                "tip_pose": t.tolist(),
                "jacobian": jacobian(path, values).tolist(),
            })
        robots.append({
            "file": name,
            "base": base,
            "tip": tip,
            "joint_names": [j["name"] for j in path],
            "joint_types": [j["type"] for j in path],
            "cases": cases,
        })
        print(f"{name} {base} -> {tip}: {len(path)} joints, {CASES} cases"
              + (", ikpy agrees to 1e-12" if check_ikpy else ""))
    OUT.write_text(json.dumps({
        "generator": "scripts/urdf_fk_reference.py (numpy + scipy.spatial.transform; ikpy cross-check)",
        "jacobian_step": H,
        "robots": robots,
    }, indent=1) + "\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
