#!/usr/bin/env python3
"""Reference colour distances for src/draw/identity (the method palette), computed independently
of the Rust code with colour-science (https://www.colour-science.org):

  - sRGB (IEC 61966-2-1) -> linear -> CIE XYZ (D65) -> CIELAB, colour.XYZ_to_Lab;
  - colour-vision deficiency: Machado, Oliveira & Fernandes (2009), severity 1.0
    (colour.blindness.matrix_cvd_Machado2009 'Deuteranomaly' / 'Protanomaly'), applied to linear
    sRGB and clipped to [0, 1];
  - distances: CIEDE2000, colour.delta_E(method='CIE 2000').

For every pair of palette entries, and for every entry against each axis colour (x red, y green,
z blue), it writes the distance in normal vision and under simulated deuteranopia and protanopia
to tests/data/palette_reference.json, together with the palette itself (0-255 sRGB) and the CVD
matrices, so that the Rust test can check its own colour science and then the palette's margins.

Run: python3 scripts/palette_reference.py   (needs numpy and colour-science >= 0.4)
"""

import itertools
import json
import pathlib
import warnings

import numpy as np

warnings.filterwarnings("ignore")
import colour  # noqa: E402

OUT = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data" / "palette_reference.json"

# The method palette of src/draw/identity (PALETTE), 0-255 sRGB, in order.
PALETTE = [
    (150, 1, 143),  # purple
    (173, 146, 106),  # tan
    (21, 155, 247),  # azure
    (30, 92, 75),  # dark teal
    (166, 109, 145),  # mauve
    (112, 106, 4),  # olive
    (139, 75, 117),  # plum
    (64, 161, 190),  # cyan
]
# draw::AXIS_COLORS, sRGB in [0, 1].
AXES = [(0.86, 0.15, 0.15), (0.10, 0.62, 0.20), (0.12, 0.32, 0.88)]
VIEWS = ["normal", "deuteranopia", "protanopia"]
MACHADO = {
    "deuteranopia": colour.blindness.matrix_cvd_Machado2009("Deuteranomaly", 1.0),
    "protanopia": colour.blindness.matrix_cvd_Machado2009("Protanomaly", 1.0),
}
SRGB = colour.RGB_COLOURSPACES["sRGB"]


def lab(rgb01, view):
    linear = colour.models.eotf_sRGB(np.asarray(rgb01, float))
    if view != "normal":
        linear = np.clip(MACHADO[view] @ linear, 0.0, 1.0)
    xyz = colour.RGB_to_XYZ(linear, SRGB, apply_cctf_decoding=False)
    return colour.XYZ_to_Lab(xyz)


def delta(a, b, view):
    return float(colour.delta_E(lab(a, view), lab(b, view), method="CIE 2000"))


def main():
    palette = [tuple(c / 255.0 for c in p) for p in PALETTE]
    pairs = [
        {"a": i, "b": j, **{v: delta(palette[i], palette[j], v) for v in VIEWS}}
        for i, j in itertools.combinations(range(len(palette)), 2)
    ]
    axes = [
        {"entry": i, "axis": k, **{v: delta(palette[i], AXES[k], v) for v in VIEWS}}
        for i in range(len(palette))
        for k in range(3)
    ]
    labs = [{v: lab(p, v).tolist() for v in VIEWS} for p in palette]
    data = {
        "palette_srgb255": PALETTE,
        "machado2009": {k: m.tolist() for k, m in MACHADO.items()},
        "lab": labs,
        "pairs": pairs,
        "axes": axes,
    }
    OUT.write_text(json.dumps(data, indent=1) + "\n")
    for view in VIEWS:
        print(view, "min pair %.2f" % min(p[view] for p in pairs), "min axis %.2f" % min(a[view] for a in axes))


if __name__ == "__main__":
    main()
