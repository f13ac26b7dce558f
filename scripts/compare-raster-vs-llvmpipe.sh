#!/usr/bin/env bash
# Image comparison of illum's rasterizer against the llvmpipe peer
# (../shared/peers/llvmpipe) on the same lit UV sphere: for each shading mode
# and each case, both programs write their last frame with --out (8-bit,
# linear values clamped to [0, 1], no gamma) and scripts/compare-png.py
# compares them (RMSE, share of pixels off by more than 2/255 in any channel
# over the whole image and over the interior, i.e. away from the silhouette).
# illum's 512×512 images of the 5,040-triangle sphere are also compared with
# the peer's committed reference images (PEER_DIR/{flat,gouraud,phong}.png).
#
# Usage: scripts/compare-raster-vs-llvmpipe.sh
#
# Environment:
#   MODES     shading modes, default "flat gouraud phong"
#   CASES     default "5k@512x512 5k@1920x1080 1m@1920x1080"
#             (5k: rings 36 × segments 72; 1m: 501 × 1000)
#   THREADS   threads for both programs (default 2; the images do not
#             depend on it)
#   PEER_PY, PEER_DIR, ILLUM  as in scripts/bench-raster-vs-llvmpipe.sh
#   OUT       output folder (default target/raster-images)
#
# Outputs in OUT: peer-MODE-CASE.png, illum-MODE-CASE.png, diff-MODE-CASE.png
# (|illum − peer| × 16, silhouette band tinted blue), compare-MODE-CASE.txt
# (compare-png.py's full report) and summary.md (the table, also printed).
set -euo pipefail
cd "$(dirname "$0")/.."
MODES=${MODES:-"flat gouraud phong"}
CASES=${CASES:-"5k@512x512 5k@1920x1080 1m@1920x1080"}
THREADS=${THREADS:-2}
PEER_PY=${PEER_PY:-/opt/peers/gl/bin/python}
PEER_DIR=${PEER_DIR:-../shared/peers/llvmpipe}
OUT=${OUT:-target/raster-images}

[ -x "$PEER_PY" ] || { echo "missing $PEER_PY (run sudo bash $PEER_DIR/setup.sh)" >&2; exit 2; }
if [ -z "${ILLUM:-}" ]; then
  cargo build --release --quiet
  ILLUM=target/release/illum
fi
mkdir -p "$OUT"
source scripts/illum-snapshot.sh
snapshot_illum "$OUT"

cmp_row() { # LABEL A B TAG
  "$PEER_PY" scripts/compare-png.py "$2" "$3" --diff "$OUT/diff-$4.png" > "$OUT/compare-$4.txt"
  "$PEER_PY" scripts/compare-png.py "$2" "$3" --label "$1" --md
}

{
  echo "| mode | mesh | resolution | RMSE (8-bit) | RMSE / 255 | max diff | > 2/255, all px (count) | > 2/255, interior (count) | interior max diff | best shift |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  for mode in $MODES; do
    for c in $CASES; do
      mesh=${c%@*}; res=${c#*@}; w=${res%x*}; h=${res#*x}
      case "$mesh" in
        1m) r=501; s=1000 ;;
        5k) r=36; s=72 ;;
        *) echo "unknown mesh '$mesh'" >&2; exit 2 ;;
      esac
      tag="$mode-$mesh-$res"
      "$PEER_PY" "$PEER_DIR/bench.py" --shading "$mode" --rings $r --segments $s \
        --width "$w" --height "$h" --frames 1 --threads "$THREADS" \
        --out "$OUT/peer-$tag.png" > "$OUT/peer-$tag.txt"
      "$ILLUM" bench raster --shading "$mode" --tessellation "${r}x${s}" --res "$res" \
        --frames 1 --threads "$THREADS" --out "$OUT/illum-$tag.png" > "$OUT/illum-$tag.txt"
      cmp_row "$mode | $mesh | $res" "$OUT/peer-$tag.png" "$OUT/illum-$tag.png" "$tag"
    done
  done
  if [[ " $CASES " == *" 5k@512x512 "* ]]; then
    for mode in $MODES; do
      ref="$PEER_DIR/$mode.png"
      [ -f "$ref" ] || continue
      cmp_row "$mode | 5k, illum vs peer's committed $mode.png | 512x512" \
        "$ref" "$OUT/illum-$mode-5k-512x512.png" "$mode-ref"
    done
  fi
} | tee "$OUT/summary.md"
echo "images and reports in $OUT" >&2
