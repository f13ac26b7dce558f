#!/opt/peers/mitsuba/bin/python
"""Image helpers for the Mitsuba validation (run with the Mitsuba venv's Python).

usage:
  mitsuba-images.py envmap MAP.pfm OUT.exr [--upsample K]
  mitsuba-images.py png IN.exr OUT.png

envmap: turns an environment map that illum reads with nearest-texel lookup
  (texel (i, j) covers u in [i/W, (i+1)/W], v in [j/H, (j+1)/H]) into a map
  for Mitsuba 3's `envmap`, whose radiance is the same up to thin bands along
  the texel edges. Mitsuba 3.9's envmap always interpolates bilinearly (it has
  no filter parameter) between samples placed at u = (i + 1/2) / W and
  v = j / (H - 1): the first and last rows lie on the poles. The output has
  K W columns and K H + 1 rows: column i' samples illum's texel column
  floor(i' / K), row j' sits at v = j' / (K H) and samples texel row j' / K,
  or on a texel edge (j' a multiple of K, not a pole) the mean of the two
  rows. Mitsuba's radiance is then illum's texel value everywhere except
  within 1/(K W) in u (1/(K H) in v) of a texel edge, where it ramps linearly
  from one texel's value to the next, symmetrically about the edge.
  Default K = 8.

png: the image clamped to [0, 1], sRGB-encoded, 8 bits (as the peer's
  render.py writes its PNG).
"""
import argparse
import sys

import numpy as np


def read_pfm(path):
    with open(path, "rb") as f:
        data = f.read()
    parts, pos = [], 0
    while len(parts) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        parts.append(data[start:pos].decode())
    pos += 1
    kind, w, h, scale = parts[0], int(parts[1]), int(parts[2]), float(parts[3])
    channels = {"PF": 3, "Pf": 1}[kind]
    dtype = "<f4" if scale < 0 else ">f4"
    img = np.frombuffer(data, dtype, w * h * channels, pos).reshape(h, w, channels)
    img = img[::-1].astype(np.float32)  # PFM rows run bottom to top
    return np.repeat(img, 3, axis=2) if channels == 1 else img


def mitsuba_envmap(texels, k):
    h = texels.shape[0]
    cols = np.repeat(texels, k, axis=1)  # column i' -> texel floor(i'/k)
    rows = []
    for jp in range(k * h + 1):
        j, r = divmod(jp, k)
        if jp == 0:
            rows.append(cols[0])
        elif jp == k * h:
            rows.append(cols[h - 1])
        elif r == 0:
            rows.append(0.5 * (cols[j - 1] + cols[j]))
        else:
            rows.append(cols[j])
    return np.ascontiguousarray(np.stack(rows), dtype=np.float32)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    e = sub.add_parser("envmap")
    e.add_argument("map")
    e.add_argument("out")
    e.add_argument("--upsample", type=int, default=8)
    p = sub.add_parser("png")
    p.add_argument("exr")
    p.add_argument("out")
    args = ap.parse_args(argv)

    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    if args.cmd == "envmap":
        texels = read_pfm(args.map)
        out = mitsuba_envmap(texels, args.upsample)
        mi.Bitmap(out, mi.Bitmap.PixelFormat.RGB).write(args.out)
        print(f"wrote {args.out} ({out.shape[1]}x{out.shape[0]}) from "
              f"{args.map} ({texels.shape[1]}x{texels.shape[0]}), K = {args.upsample}")
    else:
        bmp = mi.Bitmap(args.exr).convert(mi.Bitmap.PixelFormat.RGB,
                                          mi.Struct.Type.UInt8, True)
        bmp.write(args.out)


if __name__ == "__main__":
    sys.exit(main())
