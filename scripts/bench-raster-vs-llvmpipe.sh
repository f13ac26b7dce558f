#!/usr/bin/env bash
# Frame times of illum's rasterizer against the llvmpipe peer (Mesa software
# OpenGL, ../shared/peers/llvmpipe), on the same lit UV sphere, interleaved in
# time (the machine is shared and noisy): for every row (mesh × shading ×
# threads) each of the K rounds runs the peer and illum back to back, the
# order alternating between rounds. Each run prints `frame_ms: <median>`;
# scripts/summarize-raster-bench.py reduces the K runs per program to the
# best (min) and the median of the runs, and the speed-up
# llvmpipe ms / illum ms (> 1: illum faster).
#
# Usage: scripts/bench-raster-vs-llvmpipe.sh [K [F]]
#   K  rounds (runs of each program per row, default 3)
#   F  timed frames per run (default 10; 3 warm-up frames before)
#
# Environment:
#   MESHES    mesh sizes to run: 1m (rings 501 × segments 1000, 1,000,000
#             triangles) and/or 5k (36 × 72, 5,040), default "1m 5k"
#   MODES     shading modes, default "flat gouraud phong"
#   THREADS   thread counts (llvmpipe's LP_NUM_THREADS, illum's --threads),
#             default "2 1"
#   RES       resolution WxH, default 1920x1080
#   PEER_PY   the peer's python (default /opt/peers/gl/bin/python, from
#             sudo bash ../shared/peers/llvmpipe/setup.sh)
#   PEER_DIR  the peer (default ../shared/peers/llvmpipe)
#   ILLUM     the illum binary; without it, `cargo build --release` first
#             and use target/release/illum
#   OUT       log folder (default target/bench-raster/YYYYmmdd-HHMMSS;
#             target/bench-raster/latest points to the last one)
#
# Outputs in OUT: peer-MESH-MODE-tT-k.txt and illum-MESH-MODE-tT-k.txt (the
# full output of each run), meta.txt (commit, binary, versions, machine) and
# summary.md (the table, also printed).
set -euo pipefail
cd "$(dirname "$0")/.."
K=${1:-3}
F=${2:-10}
MESHES=${MESHES:-"1m 5k"}
MODES=${MODES:-"flat gouraud phong"}
THREADS=${THREADS:-"2 1"}
RES=${RES:-1920x1080}
PEER_PY=${PEER_PY:-/opt/peers/gl/bin/python}
PEER_DIR=${PEER_DIR:-../shared/peers/llvmpipe}
OUT=${OUT:-target/bench-raster/$(date -u +%Y%m%d-%H%M%S)}
W=${RES%x*}
H=${RES#*x}

[ -x "$PEER_PY" ] || { echo "missing $PEER_PY (run sudo bash $PEER_DIR/setup.sh)" >&2; exit 2; }
[ -f "$PEER_DIR/bench.py" ] || { echo "missing $PEER_DIR/bench.py" >&2; exit 2; }
if [ -z "${ILLUM:-}" ]; then
  cargo build --release --quiet
  ILLUM=target/release/illum
fi

mesh_args() { # MESH -> "RINGS SEGMENTS"
  case "$1" in
    1m) echo "501 1000" ;;
    5k) echo "36 72" ;;
    *) echo "unknown mesh '$1' (1m or 5k)" >&2; exit 2 ;;
  esac
}

mkdir -p "$OUT"
ln -sfn "$(basename "$OUT")" "$(dirname "$OUT")/latest" 2>/dev/null || true
source scripts/illum-snapshot.sh
snapshot_illum "$OUT" \
  "cpu: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) CPUs" \
  "rounds: $K, frames: $F, resolution: ${W}x${H}" \
  "meshes: $MESHES; modes: $MODES; threads: $THREADS"

run_peer() { # MESH MODE T ROUND
  set -- "$1" "$2" "$3" "$4" $(mesh_args "$1")
  "$PEER_PY" "$PEER_DIR/bench.py" --shading "$2" --rings "$5" --segments "$6" \
    --threads "$3" --frames "$F" --width "$W" --height "$H" \
    > "$OUT/peer-$1-$2-t$3-$4.txt"
}
run_illum() { # MESH MODE T ROUND
  set -- "$1" "$2" "$3" "$4" $(mesh_args "$1")
  "$ILLUM" bench raster --shading "$2" --tessellation "$5x$6" \
    --threads "$3" --frames "$F" --res "${W}x${H}" \
    > "$OUT/illum-$1-$2-t$3-$4.txt"
}

for round in $(seq 1 "$K"); do
  for mesh in $MESHES; do
    for mode in $MODES; do
      for t in $THREADS; do
        if [ $((round % 2)) -eq 1 ]; then order="peer illum"; else order="illum peer"; fi
        for who in $order; do
          "run_$who" "$mesh" "$mode" "$t" "$round"
          ms=$(sed -n 's/^frame_ms: *//p' "$OUT/$who-$mesh-$mode-t$t-$round.txt" | tail -1)
          printf 'round %s/%s  %-3s %-8s t=%s  %-6s %s ms\n' "$round" "$K" "$mesh" "$mode" "$t" "$who" "$ms" >&2
        done
      done
    done
  done
done

rm -f "$OUT/illum.snapshot"

/usr/bin/env python3 scripts/summarize-raster-bench.py "$OUT" | tee "$OUT/summary.md"
echo "logs in $OUT" >&2
