#!/usr/bin/env bash
# Usage: scripts/hash-images.sh [ILLUM] > hashes.txt
#
# Renders every scene of scenes/, scenes/validation/ and scenes/bench/ (and
# the built-in default scene) in every renderer, sampler and colour mode the
# scene allows, and the rasterizer in every shading mode and interpolation,
# at 4 samples per pixel and the scene's own resolution, to linear PFM, and
# prints one line per image: its SHA-256 and what it is. Two binaries that
# print the same lines render the same bits. It also hashes the text and SVG
# output of the `brdf` and `radiometry` commands.
#
# Compare two binaries:
#   scripts/hash-images.sh old/illum > old.txt
#   scripts/hash-images.sh target/release/illum > new.txt
#   diff old.txt new.txt
set -euo pipefail
cd "$(dirname "$0")/.."
ILLUM=$(realpath "${1:-target/release/illum}")
SPP=${SPP:-4}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

hash_render() {
  local label=$1
  shift
  local img="$out/img.pfm"
  rm -f "$img"
  if "$ILLUM" render "$@" --spp "$SPP" -o "$img" > /dev/null 2> "$out/err"; then
    echo "$(sha256sum < "$img" | cut -c1-16) $label"
  else
    echo "error($(tail -1 "$out/err" | cut -c1-80)) $label"
  fi
}

scenes=("" scenes/*.toml scenes/validation/*.toml scenes/bench/*.toml)
for scene in "${scenes[@]}"; do
  name=${scene:-builtin}
  args=()
  [[ -n $scene ]] && args=("$scene")
  for renderer in direct path; do
    for sampler in independent sobol; do
      hash_render "$name $renderer $sampler rgb" "${args[@]}" --renderer $renderer --sampler $sampler
    done
    hash_render "$name $renderer independent spectral" "${args[@]}" --renderer $renderer --spectral
  done
  for shading in flat gouraud phong; do
    for interpolation in perspective screen; do
      hash_render "$name raster $shading $interpolation" "${args[@]}" --renderer raster \
        --shading $shading --interpolation $interpolation
    done
  done
  hash_render "$name raster phong spectral" "${args[@]}" --renderer raster --spectral
done

# A part of an image, and two threads against one.
# (An EXR file's bytes vary from run to run with the same pixels, so the
# three parts are merged into a PFM.)
for i in 0 1 2; do
  "$ILLUM" render scenes/cornell-box.toml --tile $i/3 --spp "$SPP" -o "$out/part$i.exr" > /dev/null 2>&1
done
if "$ILLUM" merge -o "$out/merged.pfm" "$out"/part{0,1,2}.exr > /dev/null 2>&1; then
  echo "$(sha256sum < "$out/merged.pfm" | cut -c1-16) cornell-box path tiles 0-2/3 merged"
else
  echo "error cornell-box path tiles 0-2/3 merged"
fi
hash_render "models direct threads 1" scenes/models.toml --threads 1
hash_render "models direct threads 2" scenes/models.toml --threads 2

hash_text() {
  local label=$1
  shift
  echo "$( ("$@" 2>&1 || echo "exit $?") | sha256sum | cut -c1-16) $label"
}
hash_file() {
  local label=$1 file=$2
  shift 2
  rm -f "$file"
  if "$@" > /dev/null 2>&1; then
    echo "$(sha256sum < "$file" | cut -c1-16) $label"
  else
    echo "error $label"
  fi
}
ct='model = "cook-torrance", conductor = "Cu", roughness = 0.2'
ph='model = "phong", form = "normalized", exponent = 20'
hash_text "brdf eval lambert" "$ILLUM" brdf eval --material 'model = "lambert"' --wi 0,0,1 --wo 0.6,0,0.8
hash_text "brdf eval cook-torrance" "$ILLUM" brdf eval --material "$ct" --wi 0.3,0,0.95 --wo -0.6,0.1,0.8
hash_text "brdf albedo phong" "$ILLUM" brdf albedo --material "$ph"
hash_text "brdf albedo cook-torrance" "$ILLUM" brdf albedo --material "$ct"
hash_file "brdf plot" "$out/lobe.svg" "$ILLUM" brdf plot --material "$ct" --material "$ph" -o "$out/lobe.svg"
hash_file "brdf sphere" "$out/sphere.pfm" "$ILLUM" brdf sphere --material "$ct" --material "$ph" --size 64 -o "$out/sphere.pfm"
hash_file "brdf heatmap" "$out/heat.svg" "$ILLUM" brdf heatmap --material "$ct" -o "$out/heat.svg"
hash_text "radiometry sun" "$ILLUM" radiometry sun
