#!/usr/bin/env bash
# A profile-guided build of illum (docs/benchmarks.md, "Profile-guided
# build"), with the same images as `cargo build --release` (a profile
# changes which branches are laid out straight and what is inlined, never
# the arithmetic). It is faster on some renders (the direct renderer on
# scenes/default.toml by about a tenth) and not on others (the Cornell box
# path tracer, 2 % slower since e32ea1a): measure your own scene.
#
# 1. An instrumented build (target/pgo-generate).
# 2. A training run: every scene under scenes/ with the path, direct and
#    raster renderers at 96 × 96, 8 spp (a few seconds), so that the profile
#    is the whole program's, not one benchmark's.
# 3. The profiles merged with llvm-profdata (rustup's llvm-tools component).
# 4. The optimized build: target/pgo/release/illum.
#
# Usage: scripts/build-pgo.sh
# Needs: `rustup component add llvm-tools` once. The builds take the flags
# of .cargo/config.toml (x86-64-v3 on x86-64), or RUSTFLAGS if it is set.
# The path of the checkout must not contain a single quote.
set -euo pipefail
cd "$(dirname "$0")/.."
host=$(rustc -vV | sed -n 's/^host: //p')
profdata="$(rustc --print sysroot)/lib/rustlib/$host/bin/llvm-profdata"
if [ ! -x "$profdata" ]; then
    echo "build-pgo.sh: no llvm-profdata at $profdata; run 'rustup component add llvm-tools' first" >&2
    exit 2
fi
# Builds illum-cli into target dir $2 with the extra rustc flag $1, on top
# of .cargo/config.toml's flags (every matching `target.<cfg>.rustflags` is
# joined), or of RUSTFLAGS if it is set (which replaces them, as for cargo).
build() {
    if [ -n "${RUSTFLAGS+set}" ]; then
        local encoded="" f
        for f in $RUSTFLAGS; do encoded+="$f"$'\x1f'; done
        CARGO_ENCODED_RUSTFLAGS="$encoded$1" \
            cargo build --release --quiet -p illum-cli --target-dir "$2"
    else
        cargo build --release --quiet -p illum-cli --target-dir "$2" \
            --config "target.'cfg(all())'.rustflags = ['$1']"
    fi
}
data="$PWD/target/pgo-data"
rm -rf "$data"

echo "1/4 instrumented build (target/pgo-generate)" >&2
build "-Cprofile-generate=$data" target/pgo-generate

echo "2/4 training run" >&2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for scene in scenes/*.toml scenes/*/*.toml; do
    for renderer in path direct raster; do
        target/pgo-generate/release/illum render "$scene" --renderer "$renderer" \
            --spp 8 --res 96x96 -o "$out/train.exr" > /dev/null 2>&1 ||
            { echo "build-pgo.sh: training render failed: $scene ($renderer)" >&2; exit 1; }
    done
done

echo "3/4 merging the profiles" >&2
"$profdata" merge -o "$data/merged.profdata" "$data"

echo "4/4 optimized build (target/pgo)" >&2
build "-Cprofile-use=$data/merged.profdata" target/pgo
echo "target/pgo/release/illum"
