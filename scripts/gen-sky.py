#!/usr/bin/env python3
"""Writes the procedural sky of the environment validation scene.

usage: scripts/gen-sky.py [OUT.pfm]   (default: scenes/validation/sky.pfm)

An equirectangular (latitude-longitude) RGB radiance map, 96 x 48 texels,
linear float32, in illum's and Mitsuba's envmap orientation (y up):

    u = atan2(x, -z) / 2 pi (mod 1),  v = arccos(y) / pi,

v = 0 is the top row; the left and right edges look along -z, u = 1/4 along
+x. Each texel holds the value of the functions below at its centre
((i + 1/2) / W, (j + 1/2) / H):

- sky (y > 0): blue at the zenith, paler and brighter towards the horizon;
- ground (y < 0): a dim, even brown;
- sun: a Gaussian blob (standard deviation 4 deg) centred 40 deg above the
  horizon at u = 0.375, i.e. towards (+x, +y, +z): behind the camera of
  environment.toml and to its right, so that shadows fall to the left and
  away from the camera. Its brightest texel has 650 times the luminance
  of the zenith, and the 24 texels above 10 (of 4608) carry 59% of the
  map's power, so importance sampling of the map matters.

The PFM is little-endian (scale -1), rows stored bottom to top as the
format requires. Only the Python standard library is used.
"""
import math
import struct
import sys

WIDTH, HEIGHT = 96, 48
SUN_U, SUN_ELEVATION_DEG = 0.375, 40.0
SUN_SIGMA_DEG = 4.0
SUN_PEAK = (160.0, 140.0, 100.0)
ZENITH = (0.10, 0.20, 0.50)
HORIZON = (0.45, 0.50, 0.60)
GROUND = (0.12, 0.10, 0.08)


def direction(u, v):
    """The unit direction of map coordinates (u, v)."""
    theta, phi = math.pi * v, 2.0 * math.pi * u
    return (math.sin(theta) * math.sin(phi), math.cos(theta),
            -math.sin(theta) * math.cos(phi))


def radiance(d):
    x, y, z = d
    if y > 0.0:
        t = (1.0 - y) ** 2  # 0 at the zenith, 1 at the horizon
        base = [a + (b - a) * t for a, b in zip(ZENITH, HORIZON)]
    else:
        base = list(GROUND)
    s = direction(SUN_U, 0.5 - SUN_ELEVATION_DEG / 180.0)
    cos_a = max(-1.0, min(1.0, x * s[0] + y * s[1] + z * s[2]))
    a = math.degrees(math.acos(cos_a))
    g = math.exp(-0.5 * (a / SUN_SIGMA_DEG) ** 2)
    return [b + p * g for b, p in zip(base, SUN_PEAK)]


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "scenes/validation/sky.pfm"
    rows = []
    for j in range(HEIGHT):
        v = (j + 0.5) / HEIGHT
        rows.append([radiance(direction((i + 0.5) / WIDTH, v)) for i in range(WIDTH)])
    with open(out, "wb") as f:
        f.write(b"PF\n%d %d\n-1.0\n" % (WIDTH, HEIGHT))
        for row in reversed(rows):  # PFM: bottom row first
            for rgb in row:
                f.write(struct.pack("<3f", *rgb))
    print(f"wrote {out} ({WIDTH}x{HEIGHT})")


if __name__ == "__main__":
    main()
