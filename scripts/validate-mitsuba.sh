#!/usr/bin/env bash
# Validates illum's direct renderer against Mitsuba 3 (issue 5, item 5):
# renders the twin scenes scenes/validation/direct.xml (Mitsuba 3, `direct`
# integrator) and scenes/validation/direct.toml (illum, renderer = "direct")
# and compares the images with `illum compare-images` (per-channel means,
# relative mean difference, z, RMSE; a false-colour difference image).
#
# Usage: scripts/validate-mitsuba.sh [MITSUBA_SPP [ILLUM_SPP]]
#   MITSUBA_SPP  samples per pixel of the reference (default 4096); 0 reuses
#                an existing target/validation/mitsuba-direct.exr
#   ILLUM_SPP    samples per pixel of illum's render (default 1024)
#
# Environment:
#   MITSUBA_VENV     the Mitsuba peer's venv (default /opt/peers/mitsuba,
#                    from ../shared/peers/mitsuba/setup.sh)
#   MITSUBA_VARIANT  scalar_rgb (default) or llvm_ad_rgb
#   THREADS          threads for both renderers (default 2)
#   TOL              --tol of compare-images: exit 1 when any channel's
#                    |relative mean difference| exceeds it (default 0.01)
#   ILLUM            the illum binary; without it, `cargo build --release`
#                    first and use target/release/illum
#
# Outputs in target/validation/: mitsuba-direct.exr (+ .png, and
# mitsuba-direct.log with render.py's output), illum-direct.exr,
# diff-direct.png (red: illum brighter, blue: darker, full colour at ±10%).
set -euo pipefail

cd "$(dirname "$0")/.."
MITSUBA_SPP=${1:-4096}
ILLUM_SPP=${2:-1024}
PEER=../shared/peers/mitsuba
VENV=${MITSUBA_VENV:-/opt/peers/mitsuba}
VARIANT=${MITSUBA_VARIANT:-scalar_rgb}
THREADS=${THREADS:-2}
TOL=${TOL:-0.01}
OUT=target/validation
REF=$OUT/mitsuba-direct.exr
mkdir -p "$OUT"

if [[ -z "${ILLUM:-}" ]]; then
    cargo build --release --bin illum
    ILLUM=target/release/illum
fi

if [[ "$MITSUBA_SPP" != 0 ]]; then
    if [[ -x "$VENV/bin/python" && -f "$PEER/render.py" ]]; then
        echo "== Mitsuba 3 ($VARIANT, $MITSUBA_SPP spp, $THREADS threads)"
        "$VENV/bin/python" "$PEER/render.py" scenes/validation/direct.xml \
            --variant "$VARIANT" --spp "$MITSUBA_SPP" --threads "$THREADS" \
            --out "$REF" | tee "$OUT/mitsuba-direct.log"
    else
        echo "Mitsuba peer not installed ($VENV; run: bash $PEER/setup.sh as root)" >&2
        if [[ ! -f "$REF" ]]; then
            echo "and no earlier reference $REF to compare with" >&2
            exit 2
        fi
        echo "comparing with the earlier reference $REF" >&2
    fi
elif [[ ! -f "$REF" ]]; then
    echo "MITSUBA_SPP = 0 but there is no reference $REF" >&2
    exit 2
fi

echo "== illum ($ILLUM_SPP spp, $THREADS threads)"
"$ILLUM" render scenes/validation/direct.toml --spp "$ILLUM_SPP" \
    --threads "$THREADS" -o "$OUT/illum-direct.exr"

echo "== illum compare-images (tolerance $TOL)"
"$ILLUM" compare-images "$OUT/illum-direct.exr" "$REF" \
    --diff "$OUT/diff-direct.png" --tol "$TOL"
