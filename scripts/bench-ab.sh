#!/usr/bin/env bash
# Two illum binaries against each other, interleaved in time (the machine is
# shared and noisy): in each of K rounds every workload runs with A and
# with B back to back, the order alternating between rounds. Prints per
# workload the median of the rounds' ratios time(B) / time(A) (< 1: B is
# faster), the rounds B won, and each binary's best time.
#
# The workloads are the illum halves of scripts/bench-path-vs-mitsuba.sh
# (the Cornell box path-traced at 256 × 256) and of
# scripts/bench-raster-vs-llvmpipe.sh (the peer's lit sphere, 1M and 5k
# triangles, flat, Gouraud and Phong, at 1920 × 1080), and the direct
# renderer on scenes/models.toml.
#
# Usage: scripts/bench-ab.sh A B [K]
#   A, B  the two illum binaries (e.g. the previous commit's and this one's)
#   K     rounds (default 8)
#
# Environment:
#   SPP      the path tracer's samples per pixel (default 16)
#   THREADS  thread counts (default "2 1")
#   FRAMES   timed frames per raster run (default 5)
set -euo pipefail
cd "$(dirname "$0")/.."
A=$(realpath "$1")
B=$(realpath "$2")
K=${3:-8}
SPP=${SPP:-16}
THREADS=${THREADS:-"2 1"}
FRAMES=${FRAMES:-5}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# Each prints one time in seconds.
path() { # BIN THREADS
  "$1" render scenes/cornell-box.toml --renderer path --spp "$SPP" --threads "$2" \
    -o "$out/path.pfm" 2>&1 | sed -n 's/.* \([0-9.]*\) s, .*/\1/p'
}
direct() { # BIN THREADS
  "$1" render scenes/models.toml --renderer direct --spp "$SPP" --threads "$2" \
    -o "$out/direct.pfm" 2>&1 | sed -n 's/.* \([0-9.]*\) s, .*/\1/p'
}
raster() { # BIN THREADS MODE RINGSxSEGMENTS
  "$1" bench raster --shading "$3" --tessellation "$4" --threads "$2" --frames "$FRAMES" \
    --res 1920x1080 | sed -n 's/^frame_ms: *//p' | awk '{print $1 / 1000}'
}

workloads=()
for t in $THREADS; do
  workloads+=("path $t" "direct $t")
  for mode in flat gouraud phong; do
    workloads+=("raster $t $mode 501x1000" "raster $t $mode 36x72")
  done
done

echo "A: $A"
echo "B: $B"
echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) CPUs; $(date -u +%Y-%m-%dT%H:%MZ)"
echo "rounds: $K, path and direct spp: $SPP, raster frames: $FRAMES"
for round in $(seq 1 "$K"); do
  for w in "${workloads[@]}"; do
    read -r kind t rest <<< "$w"
    key=$(echo "$w" | tr ' ' '_')
    if [ $((round % 2)) -eq 1 ]; then order="A B"; else order="B A"; fi
    for who in $order; do
      bin=$A
      [ "$who" = B ] && bin=$B
      # shellcheck disable=SC2086
      s=$("$kind" "$bin" "$t" $rest)
      echo "$s" >> "$out/$key.$who"
    done
  done
done

printf '\n| workload | threads | median B/A | B faster in | best A [s] | best B [s] |\n|---|---|---|---|---|---|\n'
for w in "${workloads[@]}"; do
  read -r kind t rest <<< "$w"
  key=$(echo "$w" | tr ' ' '_')
  med=$(paste "$out/$key.A" "$out/$key.B" | awk '{print $2 / $1}' | sort -g |
    awk '{r[NR] = $1} END {print (NR % 2) ? r[(NR + 1) / 2] : (r[NR / 2] + r[NR / 2 + 1]) / 2}')
  paste "$out/$key.A" "$out/$key.B" | awk -v name="$kind $rest" -v t="$t" -v med="$med" '
    NR == 1 { ba = $1; bb = $2 }
    { won += ($2 < $1); if ($1 < ba) ba = $1; if ($2 < bb) bb = $2 }
    END { printf "| %s | %s | %.3f | %d of %d | %.4f | %.4f |\n", name, t, med, won, NR, ba, bb }'
done
