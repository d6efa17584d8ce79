#!/usr/bin/env python3
"""How close each antialiasing is to 4x MSAA: mean absolute difference (RGB, 0-255) to the
whole-frame 4x MSAA rendering of the same frame, and its ratio to the 1x rendering's.

Issue 16's bar: the default must be at most half as far from 4x as 1x is (ratio <= 0.5).

Renders frame FRAME of `so3anim interp --from euler:10,20,30 --to euler:150,-60,120 --frames 12`
three times with the binary given: `--msaa 1`, the adapter's default, `--msaa 4`, then compares.
Needs numpy and Pillow (the peers' Python has both: /tmp/so3peers/bin/python).

    /tmp/so3peers/bin/python scripts/antialiasing_mad.py target/release/so3anim [--size 1280x720]

`tests/render/renderer.rs` (the_default_antialiasing_is_at_least_twice_as_close_...) checks the
same measure on its own frame at 640x360 with every test run.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image


def mad(a, b):
    """Mean absolute difference of the RGB channels of two same-sized images, 0-255."""
    x = np.asarray(a.convert("RGB"), dtype=np.float64)
    y = np.asarray(b.convert("RGB"), dtype=np.float64)
    if x.shape != y.shape:
        raise SystemExit(f"the images differ in size: {x.shape} vs {y.shape}")
    return float(np.abs(x - y).mean())


def render(binary, out, msaa, size, frame):
    args = [binary, "interp", "--from", "euler:10,20,30", "--to", "euler:150,-60,120",
            "--frames", "12", "--size", size, "--quiet", "--out", out]
    if msaa is not None:
        args += ["--msaa", str(msaa)]
    env = dict(os.environ, XDG_RUNTIME_DIR=os.environ.get("XDG_RUNTIME_DIR", "/tmp"))
    subprocess.run(args, check=True, env=env)
    with open(os.path.join(out, "manifest.json")) as f:
        aa = json.load(f).get("render", {}).get("antialiasing", "?")
    return Image.open(os.path.join(out, f"frame_{frame:04d}.png")), aa


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("binary", help="the so3anim binary, e.g. target/release/so3anim")
    p.add_argument("--size", default="1280x720")
    p.add_argument("--frame", type=int, default=5)
    a = p.parse_args()
    with tempfile.TemporaryDirectory(prefix="so3anim-mad-") as tmp:
        runs = {}
        for name, msaa in [("1x", 1), ("default", None), ("4x", 4)]:
            runs[name] = render(a.binary, os.path.join(tmp, name), msaa, a.size, a.frame)
        four = runs["4x"][0]
        one = mad(runs["1x"][0], four)
        print(f"interp frame {a.frame} at {a.size}: mean absolute difference to whole-frame 4x MSAA")
        for name in ["1x", "default", "4x"]:
            image, aa = runs[name]
            d = mad(image, four)
            ratio = d / one if one > 0 else float("nan")
            print(f"  {name:<8} ({aa}): {d:.4f}  ratio to 1x {ratio:.3f}")
        d = mad(runs["default"][0], four)
        ok = d <= 0.5 * one
        print("default at most half as far from 4x as 1x:", "yes" if ok else "NO")
        return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
