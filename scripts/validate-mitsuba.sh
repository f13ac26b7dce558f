#!/usr/bin/env bash
# Validates illum's direct renderer against Mitsuba 3 (docs/validation.md):
# for each twin scene pair scenes/validation/NAME.xml (Mitsuba 3, `direct`
# integrator) and scenes/validation/NAME.toml (illum, renderer = "direct"),
# renders both and compares the images with `illum compare-images`
# (per-channel means, relative mean difference, z, RMSE; a false-colour
# difference image).
#
# Usage: scripts/validate-mitsuba.sh [NAME...] [MITSUBA_SPP [ILLUM_SPP]]
#   NAME         scene pairs to run: direct, environment (default: all
#                scenes/validation/*.xml that have a .toml twin)
#   MITSUBA_SPP  samples per pixel of the reference (default 4096); 0 reuses
#                an existing target/validation/mitsuba-NAME.exr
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
# The environment scene's map: illum reads scenes/validation/sky.pfm
# (scripts/gen-sky.py) with nearest-texel lookup; Mitsuba's envmap always
# interpolates bilinearly, so it gets target/validation/sky-mitsuba.exr, the
# map replicated 8 x 8 by scripts/mitsuba-images.py (the same radiance except
# in thin bands along the texel edges).
#
# Outputs in target/validation/, for each NAME: mitsuba-NAME.exr (+ .png,
# and mitsuba-NAME.log with render.py's output), illum-NAME.exr (+ .png when
# the Mitsuba venv is there, and illum-NAME.log), compare-NAME.txt (the
# comparison), diff-NAME.png (red: illum brighter, blue: darker, full colour
# at ±10%).
set -euo pipefail

cd "$(dirname "$0")/.."
NAMES=()
SPPS=()
for arg in "$@"; do
    if [[ "$arg" =~ ^[0-9]+$ ]]; then
        SPPS+=("$arg")
    elif [[ -f "scenes/validation/$arg.toml" && -f "scenes/validation/$arg.xml" ]]; then
        NAMES+=("$arg")
    else
        echo "no twin scenes scenes/validation/$arg.toml and .xml" >&2
        exit 2
    fi
done
if [[ ${#NAMES[@]} == 0 ]]; then
    for xml in scenes/validation/*.xml; do
        name=$(basename "$xml" .xml)
        [[ -f "scenes/validation/$name.toml" ]] && NAMES+=("$name")
    done
fi
MITSUBA_SPP=${SPPS[0]:-4096}
ILLUM_SPP=${SPPS[1]:-1024}
PEER=../shared/peers/mitsuba
VENV=${MITSUBA_VENV:-/opt/peers/mitsuba}
VARIANT=${MITSUBA_VARIANT:-scalar_rgb}
THREADS=${THREADS:-2}
TOL=${TOL:-0.01}
OUT=target/validation
mkdir -p "$OUT"

if [[ -z "${ILLUM:-}" ]]; then
    cargo build --release --bin illum
    ILLUM=target/release/illum
fi
HAVE_MITSUBA=0
if [[ -x "$VENV/bin/python" && -f "$PEER/render.py" ]]; then
    HAVE_MITSUBA=1
fi

status=0
for name in "${NAMES[@]}"; do
    REF=$OUT/mitsuba-$name.exr
    echo "==== $name"
    if [[ "$MITSUBA_SPP" != 0 ]]; then
        if [[ $HAVE_MITSUBA == 1 ]]; then
            if [[ "$name" == environment ]]; then
                "$VENV/bin/python" scripts/mitsuba-images.py envmap \
                    scenes/validation/sky.pfm "$OUT/sky-mitsuba.exr" --upsample 8
            fi
            echo "== Mitsuba 3 ($VARIANT, $MITSUBA_SPP spp, $THREADS threads)"
            "$VENV/bin/python" "$PEER/render.py" "scenes/validation/$name.xml" \
                --variant "$VARIANT" --spp "$MITSUBA_SPP" --threads "$THREADS" \
                --out "$REF" | tee "$OUT/mitsuba-$name.log"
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
    "$ILLUM" render "scenes/validation/$name.toml" --spp "$ILLUM_SPP" \
        --threads "$THREADS" -o "$OUT/illum-$name.exr" 2>&1 | tee "$OUT/illum-$name.log"
    if [[ $HAVE_MITSUBA == 1 ]]; then
        "$VENV/bin/python" scripts/mitsuba-images.py png \
            "$OUT/illum-$name.exr" "$OUT/illum-$name.png"
    fi

    echo "== illum compare-images (tolerance $TOL)"
    # With pipefail, the pipe fails when compare-images does.
    if ! "$ILLUM" compare-images "$OUT/illum-$name.exr" "$REF" \
        --diff "$OUT/diff-$name.png" --tol "$TOL" | tee "$OUT/compare-$name.txt"; then
        status=1
    fi
done
exit $status
