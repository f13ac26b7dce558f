#!/usr/bin/env bash
# Usage: scripts/fuzz.sh TARGET SECONDS [JOBS]
#
# Runs one fuzz target of fuzz/ (scene, material, obj, pfm, exr,
# checkpoint) with cargo fuzz (libFuzzer, optimized; needs the nightly
# toolchain and `cargo install cargo-fuzz`) for SECONDS, on JOBS processes
# (default 1; SANITIZER=address|none overrides the choice made below).
# The first run seeds fuzz/corpus/TARGET from
# scenes/: the scene files, their materials as inline snippets, the OBJ
# meshes, the PFM maps, and an EXR image and checkpoint rendered from the
# default scene. A crash, a failed assertion, an arithmetic overflow, a
# hang (-timeout, 10 s) or an allocation of over 2 GiB stops the run, and
# the input is saved in fuzz/artifacts/TARGET/; reproduce it with (in fuzz/)
#   cargo +nightly fuzz run -O -s none --target-dir target/none TARGET artifacts/TARGET/crash-…
# The log, with libFuzzer's final statistics (executions, coverage), is
# fuzz/logs/TARGET.log. Fuzzing is not part of .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."
target=${1:?usage: scripts/fuzz.sh TARGET SECONDS [JOBS]}
seconds=${2:?usage: scripts/fuzz.sh TARGET SECONDS [JOBS]}
jobs=${3:-1}
case $target in
  scene | material | obj | pfm | exr | checkpoint) ;;
  *)
    echo "unknown target $target: scene, material, obj, pfm, exr or checkpoint" >&2
    exit 2
    ;;
esac
corpus=fuzz/corpus/$target
mkdir -p "$corpus" fuzz/logs

seed() {
  case $target in
    scene)
      cp scenes/*.toml scenes/*/*.toml "$corpus"/
      ;;
    material)
      # Each [[material]] table of the scenes, as one line of key = value.
      python3 - "$corpus" scenes/*.toml <<'EOF'
import pathlib, sys
out = pathlib.Path(sys.argv[1])
n = 0
for f in sys.argv[2:]:
    for block in pathlib.Path(f).read_text().split("[[")[1:]:
        head, _, body = block.partition("\n")
        if head.startswith("material]]"):
            keys = [l.split("#")[0].strip() for l in body.splitlines()]
            keys = [k for k in keys if "=" in k and not k.startswith("[")]
            (out / f"material-{n}").write_text(", ".join(keys))
            n += 1
EOF
      ;;
    obj)
      # The meshes cut down to their first 130 vertices and the faces among
      # them (small inputs run fast, and -max_len would cut the faces off).
      for f in scenes/meshes/*.obj; do
        python3 - "$f" > "$corpus/$(basename "$f")" <<'EOF'
import sys
count, keep = {"v": 0, "vn": 0, "vt": 0}, []
for line in open(sys.argv[1]):
    kind = line.split(" ", 1)[0]
    if kind in count:
        count[kind] += 1
        if count[kind] <= 130:
            keep.append(line)
    elif kind == "f":
        refs = [int(i) for v in line.split()[1:] for i in v.split("/") if i]
        if max(refs) <= 130:
            keep.append(line)
    else:
        keep.append(line)
sys.stdout.write("".join(keep))
EOF
      done
      ;;
    pfm)
      cp scenes/validation/*.pfm "$corpus"/
      ;;
    exr | checkpoint)
      cargo build --release --quiet
      local img
      img=$(mktemp -d)
      target/release/illum render --res 24x16 --spp 2 -o "$img/default.exr" \
        --checkpoint "$img/checkpoint.exr" > /dev/null 2>&1
      if [ "$target" = exr ]; then
        cp "$img/default.exr" "$corpus"/
      else
        cp "$img/checkpoint.exr" "$corpus"/
      fi
      rm -rf "$img"
      ;;
  esac
}

if [ -z "$(ls -A "$corpus")" ]; then
  seed
fi
# The scene target reaches the BVH traversal and the rasterizer, which use
# unsafe code: AddressSanitizer there. The readers are safe Rust (as is the
# exr crate): no sanitizer, for speed. Overflow checks and debug assertions
# as fuzz/Cargo.toml sets them (everywhere but in the exr crate).
case $target in
  scene) sanitizer=address ;;
  *) sanitizer=none ;;
esac
sanitizer=${SANITIZER:-$sanitizer}
case $target in
  exr | checkpoint) max_len=65536 ;;
  *) max_len=8192 ;;
esac
cd fuzz
cargo +nightly fuzz run "$target" "corpus/$target" -O -s "$sanitizer" \
  --target-dir "target/$sanitizer" --jobs "$jobs" -- \
  -max_total_time="$seconds" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 \
  -malloc_limit_mb=2048 -print_final_stats=1 2>&1 | tee "logs/$target.log"
