#!/usr/bin/env python3
"""Summarizes the logs of bench-raster-vs-llvmpipe.sh: per row (mesh,
shading, threads), the best (min) and the median of the runs' `frame_ms`
for llvmpipe and illum, and the speed-up llvmpipe ms / illum ms (> 1: illum
faster) for both figures. Standard library only.

Usage: summarize-raster-bench.py [LOG_DIR]   (default target/bench-raster/latest)
"""
import collections
import glob
import os
import re
import statistics
import sys

MESHES = {"1m": ("R=501 S=1000", 0), "5k": ("R=36 S=72", 1)}
MODES = {"flat": 0, "gouraud": 1, "phong": 2}
NAME = re.compile(r"(peer|illum)-(\w+)-(\w+)-t(\d+)-(\d+)\.txt$")


def parse(path):
    ms = tris = None
    for line in open(path):
        m = re.match(r"frame_ms: *([\d.]+)", line)
        if m:
            ms = float(m.group(1))
        m = re.match(r"triangles: *(\d+)", line)
        if m:
            tris = int(m.group(1))
    return ms, tris


def main(d):
    runs = collections.defaultdict(lambda: collections.defaultdict(list))
    tris = {}
    missing = []
    for path in sorted(glob.glob(os.path.join(d, "*.txt"))):
        m = NAME.search(os.path.basename(path))
        if not m:
            continue
        who, mesh, mode, t = m.group(1), m.group(2), m.group(3), int(m.group(4))
        ms, n = parse(path)
        if ms is None:
            missing.append(os.path.basename(path))
            continue
        runs[(mesh, mode, t)][who].append(ms)
        if n is not None:
            tris[(mesh, who)] = n

    def key(k):
        mesh, mode, t = k
        return (MESHES.get(mesh, (mesh, 9))[1], MODES.get(mode, 9), -t)

    print("| mesh | triangles | shading | threads | runs | llvmpipe best ms | illum best ms "
          "| speed-up (best) | llvmpipe median ms | illum median ms | speed-up (median) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for k in sorted(runs, key=key):
        v = runs[k]
        if "peer" not in v or "illum" not in v:
            continue
        mesh, mode, t = k
        p, i = v["peer"], v["illum"]
        pb, ib = min(p), min(i)
        pm, im = statistics.median(p), statistics.median(i)
        n = tris.get((mesh, "illum"), tris.get((mesh, "peer"), "?"))
        if tris.get((mesh, "illum")) != tris.get((mesh, "peer")):
            n = f"{tris.get((mesh, 'peer'))} / {tris.get((mesh, 'illum'))} (!)"
        elif isinstance(n, int):
            n = f"{n:,}"
        runs_s = f"{len(p)}+{len(i)}" if len(p) != len(i) else str(len(p))
        print(f"| {MESHES.get(mesh, (mesh,))[0]} | {n} | {mode} | {t} | {runs_s} "
              f"| {pb:.1f} | {ib:.1f} | {pb / ib:.2f} "
              f"| {pm:.1f} | {im:.1f} | {pm / im:.2f} |")
    if missing:
        print(f"\nruns without frame_ms (failed?): {', '.join(missing)}", file=sys.stderr)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "target/bench-raster/latest")
