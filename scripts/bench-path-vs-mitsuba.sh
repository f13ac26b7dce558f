#!/usr/bin/env bash
# The path tracer against Mitsuba 3 on the Cornell box (docs/benchmarks.md,
# "Path tracer against Mitsuba 3"): scenes/cornell-box.toml and its twin
# ../shared/peers/mitsuba/cornell.xml at 256 × 256, interleaved in time (the
# machine is shared and noisy).
#
# 1. Equal samples: in each of K rounds, for each thread count, Mitsuba's
#    scalar_rgb and llvm_ad_rgb variants (render.py's render_seconds, after
#    one untimed warm-up run of each) and illum (the render time of its
#    summary line) at SPP samples per pixel, back to back. Prints the best
#    time of each and the ratios.
# 2. Equal time: illum at SPP (independent and Sobol samplers) and Mitsuba
#    llvm_ad_rgb at the spp counts in EQUAL_SPP, each image's RMSE against
#    the peer's reference ref_cornell.exr (`illum compare-images`), on the
#    largest thread count.
#
# Usage: scripts/bench-path-vs-mitsuba.sh [K [SPP]]
#   K    rounds (default 3)
#   SPP  samples per pixel (default 64)
#
# Environment:
#   THREADS       thread counts (default "2 1")
#   EQUAL_SPP     Mitsuba spp counts for the equal-time table (default "128 160")
#   MITSUBA_VENV  the Mitsuba peer's venv (default /opt/peers/mitsuba)
#   ILLUM         the illum binary; without it, `cargo build --release`
#                 first and use target/release/illum
#   OUT           log folder (default target/bench-path/YYYYmmdd-HHMMSS)
set -euo pipefail
cd "$(dirname "$0")/.."
K=${1:-3}
SPP=${2:-64}
THREADS=${THREADS:-"2 1"}
EQUAL_SPP=${EQUAL_SPP:-"128 160"}
VENV=${MITSUBA_VENV:-/opt/peers/mitsuba}
PEER=../shared/peers/mitsuba
OUT=${OUT:-target/bench-path/$(date -u +%Y%m%d-%H%M%S)}
if [ -z "${ILLUM:-}" ]; then
    cargo build --release --quiet
    ILLUM=target/release/illum
fi
[ -x "$VENV/bin/python" ] || { echo "no Mitsuba venv at $VENV (run $PEER/setup.sh)" >&2; exit 2; }
mkdir -p "$OUT"
source scripts/illum-snapshot.sh
snapshot_illum "$OUT" "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) CPUs" \
    "mitsuba: $("$VENV/bin/python" -c 'import mitsuba; print(mitsuba.__version__)')" \
    "rounds: $K, spp: $SPP, threads: $THREADS"

mitsuba() { # variant spp threads out -> render seconds
    "$VENV/bin/python" "$PEER/render.py" "$PEER/cornell.xml" --variant "$1" --spp "$2" \
        --threads "$3" --out "$4" | awk '/^render_seconds:/ {print $2}'
}
illum() { # spp threads sampler out -> render seconds
    "$ILLUM" render scenes/cornell-box.toml --renderer path --spp "$1" --threads "$2" \
        --sampler "$3" -o "$4" 2>&1 | sed -n 's/.* \([0-9.]*\) s, .*/\1/p'
}
rmse() { "$ILLUM" compare-images "$1" "$PEER/ref_cornell.exr" | sed -n 's/.*(all channels \([0-9.]*\)).*/\1/p'; }

# Warm-up (Dr.Jit's kernel cache, the page cache).
for v in scalar_rgb llvm_ad_rgb; do mitsuba "$v" "$SPP" 2 "$OUT/warm.exr" > /dev/null; done
illum 4 2 independent "$OUT/warm.exr" > /dev/null

declare -A best
for k in $(seq "$K"); do
    for t in $THREADS; do
        for who in scalar_rgb llvm_ad_rgb illum; do
            if [ "$who" = illum ]; then
                s=$(illum "$SPP" "$t" independent "$OUT/illum.exr")
            else
                s=$(mitsuba "$who" "$SPP" "$t" "$OUT/$who.exr")
            fi
            echo "round $k/$K  threads $t  $who  $s s" | tee -a "$OUT/runs.txt"
            key="$who-$t"
            best[$key]=$(python3 -c "print(min(${best[$key]:-1e9}, $s))")
        done
    done
done

{
    echo
    echo "## Equal samples ($SPP spp, 256 × 256, best of $K rounds)"
    echo
    echo "| threads | Mitsuba scalar_rgb | Mitsuba llvm_ad_rgb | illum | illum vs scalar_rgb | illum vs llvm_ad_rgb |"
    echo "|---|---|---|---|---|---|"
    for t in $THREADS; do
        s=${best[scalar_rgb-$t]} l=${best[llvm_ad_rgb-$t]} i=${best[illum-$t]}
        python3 -c "print(f'| $t | {$s:.2f} s | {$l:.2f} s | {$i:.2f} s | {$s / $i:.2f} | {$l / $i:.2f} |')"
    done
    echo
    t=$(echo $THREADS | tr ' ' '\n' | sort -n | tail -n 1)
    echo "## Equal time ($t threads, RMSE over all channels against ref_cornell.exr)"
    echo
    echo "| renderer | spp | time | RMSE |"
    echo "|---|---|---|---|"
    for sampler in independent sobol; do
        s=$(illum "$SPP" "$t" "$sampler" "$OUT/illum-$sampler.exr")
        echo "| illum, $sampler sampler | $SPP | $s s | $(rmse "$OUT/illum-$sampler.exr") |"
    done
    for n in $EQUAL_SPP; do
        s=$(mitsuba llvm_ad_rgb "$n" "$t" "$OUT/mitsuba-$n.exr")
        echo "| Mitsuba llvm_ad_rgb | $n | $s s | $(rmse "$OUT/mitsuba-$n.exr") |"
    done
} | tee "$OUT/summary.md"
echo "logs in $OUT"
