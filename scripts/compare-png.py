#!/opt/peers/gl/bin/python
"""Compares two 8-bit RGB PNGs of the same size, e.g. illum's and the
llvmpipe peer's `--out` images of the same scene (numpy and pillow: run it
with the peer's venv, /opt/peers/gl/bin/python).

Prints:
  rmse          root mean square difference over all pixels and channels,
                in 8-bit units and divided by 255
  max_abs       largest difference in any channel
  mean_diff     mean signed difference B - A per channel over the pixels
                covered in both images (a bias, e.g. gamma, shows here)
  coverage      pixels covered (not background) in A, in B, and in only one
  over_tol      share of all pixels differing by more than TOL (default 2)
                in any channel
  interior      pixels covered in both images whose 8-neighbours (within
                --margin px, default 1) are covered in both images too, i.e.
                silhouette pixels excluded; the share of them over TOL, and
                the RMSE and max_abs over them
  best_shift    the integer shift of B (dx, dy in -2..2) with the smallest
                interior RMSE; anything but (0, 0) hints at an offset

Usage: compare-png.py A.png B.png [--diff DIFF.png] [--tol 2] [--margin 1]
                      [--bg 16,16,24] [--label NAME] [--md]
  --diff  writes |B - A| amplified (×16, clamped); the silhouette band
          (covered pixels outside the interior) tinted blue
  --md    prints one markdown table row instead:
          | label | rmse | rmse/255 | max | >tol all (px) | >tol interior (px) | interior max | shift |
"""
import argparse
import sys

import numpy as np
from PIL import Image


def load(path):
    return np.asarray(Image.open(path).convert("RGB"), dtype=np.int32)


def dilate(mask, r):
    """True where mask is True within a (2r+1)² square (edges replicated)."""
    if r <= 0:
        return mask
    p = np.pad(mask, r, mode="edge")
    h, w = mask.shape
    out = np.zeros_like(mask)
    for dy in range(2 * r + 1):
        for dx in range(2 * r + 1):
            out |= p[dy:dy + h, dx:dx + w]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--diff", metavar="DIFF.png")
    ap.add_argument("--tol", type=int, default=2, help="8-bit tolerance (default 2)")
    ap.add_argument("--margin", type=int, default=1, help="silhouette margin in px (default 1)")
    ap.add_argument("--bg", default="16,16,24", help="background RGB8 (default 16,16,24)")
    ap.add_argument("--label", default=None)
    ap.add_argument("--md", action="store_true", help="one markdown table row")
    args = ap.parse_args()

    a, b = load(args.a), load(args.b)
    if a.shape != b.shape:
        sys.exit(f"sizes differ: {args.a} {a.shape[1]}x{a.shape[0]}, {args.b} {b.shape[1]}x{b.shape[0]}")
    bg = np.array([int(v) for v in args.bg.split(",")], dtype=np.int32)
    bg_a = (a == bg).all(-1)
    bg_b = (b == bg).all(-1)
    d = b - a
    ad = np.abs(d)
    n = ad.shape[0] * ad.shape[1]

    rmse = float(np.sqrt((d.astype(np.float64) ** 2).mean()))
    over = ad.max(-1) > args.tol
    both = ~bg_a & ~bg_b
    interior = ~dilate(bg_a | bg_b, args.margin)
    ni = int(interior.sum())
    di = d[interior].astype(np.float64)
    rmse_i = float(np.sqrt((di ** 2).mean())) if ni else float("nan")
    max_i = int(ad[interior].max()) if ni else 0
    over_i = float(over[interior].mean()) if ni else float("nan")
    mean_diff = d[both].mean(0) if both.any() else np.zeros(3)

    # best integer shift of B against A over the interior (away from the border)
    best = None
    r = 2
    core = interior.copy()
    core[:r, :] = core[-r:, :] = False
    core[:, :r] = core[:, -r:] = False
    if core.any():
        ys, xs = np.nonzero(core)
        for dy in range(-r, r + 1):
            for dx in range(-r, r + 1):
                e = b[ys + dy, xs + dx] - a[ys, xs]
                s = float(np.sqrt((e.astype(np.float64) ** 2).mean()))
                if best is None or s < best[0] - 1e-9:
                    best = (s, dx, dy)
                if (dx, dy) == (0, 0):
                    s0 = s
        if abs(best[0] - s0) < 1e-9:
            best = (s0, 0, 0)

    label = args.label or f"{args.a} vs {args.b}"
    shift = f"({best[1]}, {best[2]})" if best else "-"
    if args.md:
        print(f"| {label} | {rmse:.3f} | {rmse / 255:.5f} | {int(ad.max())} "
              f"| {100 * over.mean():.4f}% ({int(over.sum())}) "
              f"| {100 * over_i:.4f}% ({int(over[interior].sum())}) | {max_i} | {shift} |")
    else:
        print(f"compare: {label}")
        print(f"size: {a.shape[1]}x{a.shape[0]}")
        print(f"rmse: {rmse:.4f} (8-bit)  {rmse / 255:.6f} (/255)")
        print(f"max_abs: {int(ad.max())}")
        print(f"mean_diff_b_minus_a (covered in both): "
              f"{mean_diff[0]:+.4f} {mean_diff[1]:+.4f} {mean_diff[2]:+.4f}")
        print(f"coverage: a {int((~bg_a).sum())}  b {int((~bg_b).sum())}  "
              f"only_one {int((bg_a ^ bg_b).sum())}")
        print(f"over_tol: {int(over.sum())} of {n} px = {100 * over.mean():.4f}% (tol {args.tol})")
        print(f"interior: {ni} px (margin {args.margin}); over_tol {int(over[interior].sum())} "
              f"= {100 * over_i:.4f}%; rmse {rmse_i:.4f}; max_abs {max_i}")
        hist = np.bincount(np.minimum(ad[interior].max(-1), 9), minlength=10) if ni else []
        print("interior max-channel |diff| histogram 0..8,9+: " + " ".join(str(int(v)) for v in hist))
        if best:
            print(f"best_shift (dx, dy) of b: {shift}  interior rmse {best[0]:.4f} (at (0,0): {s0:.4f})")

    if args.diff:
        img = np.clip(ad * 16, 0, 255).astype(np.uint8)
        edge = dilate(bg_a | bg_b, args.margin) & ~(bg_a & bg_b)
        img[edge] = np.maximum(img[edge], np.array([0, 0, 96], dtype=np.uint8))
        Image.fromarray(img).save(args.diff)


if __name__ == "__main__":
    main()
