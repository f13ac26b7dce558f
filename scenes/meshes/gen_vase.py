#!/usr/bin/env python3
"""Writes a vase of revolution (after the vases of Cook and Torrance 1981)
with smooth vertex normals, standing on y = 0, height 1.

Usage: gen_vase.py [--profile vase|bottle|bowl] [OUT.obj]
(default: the vase profile, max radius ~0.38, to vase.obj next to this script;
other profiles default to vase-PROFILE.obj)
"""
import math
import os
import sys

SEGMENTS = 64   # around the axis
STEPS = 48      # along the profile


def vase(y):
    """Radius r(y) at height y in [0, 1]: foot, belly, neck, lip."""
    r = 0.16 + 0.22 * math.sin(math.pi * min(1.0, y / 0.8)) ** 1.5
    r -= 0.09 * math.exp(-((y - 0.82) / 0.07) ** 2)   # neck
    r += 0.05 * math.exp(-((y - 0.98) / 0.03) ** 2)   # lip
    return max(r, 0.05)


def bottle(y):
    """A round body below a long narrow neck with a flared lip."""
    body = 0.30 * math.sqrt(max(0.0, 1.0 - ((y - 0.3) / 0.32) ** 2)) if y < 0.62 else 0.0
    neck = 0.06 + 0.04 * math.exp(-((y - 1.0) / 0.04) ** 2)
    return max(body, neck, 0.12 if y < 0.02 else 0.0)


def bowl(y):
    """A wide low bowl on a short foot."""
    if y < 0.08:
        return 0.18
    t = (y - 0.08) / 0.92
    return 0.18 + 0.30 * math.sin(0.5 * math.pi * t) ** 0.7 + 0.03 * math.exp(-((y - 1.0) / 0.03) ** 2)


PROFILES = {"vase": vase, "bottle": bottle, "bowl": bowl}


def main():
    args = sys.argv[1:]
    name = "vase"
    if args[:1] == ["--profile"]:
        name, args = args[1], args[2:]
    profile = PROFILES[name]
    default = "vase.obj" if name == "vase" else "vase-%s.obj" % name
    out = args[0] if args else os.path.join(os.path.dirname(os.path.abspath(__file__)), default)
    pts = [(profile(i / STEPS), i / STEPS) for i in range(STEPS + 1)]
    # Profile normals from finite differences (outward in r, against dr/dy).
    nrm = []
    for i in range(STEPS + 1):
        a, b = pts[max(0, i - 1)], pts[min(STEPS, i + 1)]
        dr, dy = b[0] - a[0], b[1] - a[1]
        l = math.hypot(dr, dy)
        nrm.append((dy / l, -dr / l))
    lines = ["# vase of revolution, gen_vase.py: %d segments x %d steps" % (SEGMENTS, STEPS)]
    if name != "vase":
        lines[0] += ", profile %s" % name
    for (r, y) in pts:
        for j in range(SEGMENTS):
            p = 2 * math.pi * j / SEGMENTS
            lines.append("v %.6f %.6f %.6f" % (r * math.cos(p), y, r * math.sin(p)))
    for (nr, ny) in nrm:
        for j in range(SEGMENTS):
            p = 2 * math.pi * j / SEGMENTS
            lines.append("vn %.6f %.6f %.6f" % (nr * math.cos(p), ny, nr * math.sin(p)))
    # Bottom cap centre, with a downward normal.
    lines.append("v 0 0 0")
    lines.append("vn 0 -1 0")
    centre = (STEPS + 1) * SEGMENTS + 1
    def idx(i, j):
        return i * SEGMENTS + (j % SEGMENTS) + 1
    for i in range(STEPS):
        for j in range(SEGMENTS):
            a, b, c, d = idx(i, j), idx(i, j + 1), idx(i + 1, j), idx(i + 1, j + 1)
            # Counter-clockwise seen from outside.
            lines.append("f %d//%d %d//%d %d//%d" % (a, a, c, c, b, b))
            lines.append("f %d//%d %d//%d %d//%d" % (b, b, c, c, d, d))
    for j in range(SEGMENTS):
        a, b = idx(0, j), idx(0, j + 1)
        lines.append("f %d//%d %d//%d %d//%d" % (centre, centre, a, centre, b, centre))
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
