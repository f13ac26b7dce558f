#!/usr/bin/env bash
# The per-pixel test of illum's path tracer against Mitsuba 3's reference
# Cornell box (docs/validation.md, "Per pixel, accounting for the noise"):
# K illum renders of scenes/cornell-box.toml with different seeds give each
# pixel's mean and standard error; K Mitsuba renders of
# ../shared/peers/mitsuba/cornell.xml at the same spp give the noise of
# Mitsuba's own sampler (independent pixel positions), which, divided by the
# reference's spp ratio, is the reference's noise; scripts/pixel-test.py
# then tests every pixel and channel (t-test, Holm-Bonferroni).
#
# Usage: scripts/validate-cornell-pixels.sh [K [SPP [RATIO]]]
#   K      renders per program (default 8)
#   SPP    samples per pixel of each render (default 128)
#   RATIO  the reference's spp over SPP (default 30: ref_cornell.exr's
#          spp is not recorded; its noise against Mitsuba's own renders
#          puts it near 30 × 128)
#
# Environment:
#   MITSUBA_VENV     the Mitsuba peer's venv (default /opt/peers/mitsuba)
#   MITSUBA_VARIANT  default llvm_ad_rgb
#   THREADS          threads for both renderers (default 2)
#   ILLUM            the illum binary; without it, `cargo build --release`
#                    first and use target/release/illum
#
# Outputs in target/validation/cornell-pixels/: illum-sS.exr, mitsuba-sS.exr
# and report.txt (three runs of the test: illum with the reference's noise
# from Mitsuba's renders, illum with it from illum's own renders, and
# Mitsuba's renders themselves). Exits 1 when the first run rejects.
set -euo pipefail

cd "$(dirname "$0")/.."
K=${1:-8}
SPP=${2:-128}
RATIO=${3:-30}
VENV=${MITSUBA_VENV:-/opt/peers/mitsuba}
VARIANT=${MITSUBA_VARIANT:-llvm_ad_rgb}
THREADS=${THREADS:-2}
PEER=../shared/peers/mitsuba
OUT=target/validation/cornell-pixels
if [ -z "${ILLUM:-}" ]; then
    cargo build --release --quiet
    ILLUM=target/release/illum
fi
[ -x "$VENV/bin/python" ] || { echo "no Mitsuba venv at $VENV (run $PEER/setup.sh)" >&2; exit 2; }
mkdir -p "$OUT"
for s in $(seq "$K"); do
    "$ILLUM" render scenes/cornell-box.toml --renderer path --spp "$SPP" --seed "$s" \
        --threads "$THREADS" -o "$OUT/illum-s$s.exr" | tail -n 1
    "$VENV/bin/python" "$PEER/render.py" "$PEER/cornell.xml" --variant "$VARIANT" --spp "$SPP" \
        --threads "$THREADS" --seed "$s" --out "$OUT/mitsuba-s$s.exr" | grep render_seconds
done
pixel_test() { "$VENV/bin/python" scripts/pixel-test.py "$PEER/ref_cornell.exr" "$@"; }
report="$OUT/report.txt"
echo "# illum, the reference's noise from Mitsuba's renders (the test)" > "$report"
status=0
pixel_test "$OUT"/illum-s*.exr --ref-spp-ratio "$RATIO" --ref-noise "$OUT"/mitsuba-s*.exr >> "$report" || status=$?
printf '\n# illum, the reference'"'"'s noise from illum'"'"'s own renders (understated at edges)\n' >> "$report"
pixel_test "$OUT"/illum-s*.exr --ref-spp-ratio "$RATIO" >> "$report" || true
printf '\n# Mitsuba'"'"'s renders (the noise model checked on the reference'"'"'s own renderer)\n' >> "$report"
pixel_test "$OUT"/mitsuba-s*.exr --ref-spp-ratio "$RATIO" >> "$report" || true
cat "$report"
exit "$status"
