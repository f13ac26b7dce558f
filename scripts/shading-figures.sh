#!/usr/bin/env bash
# Regenerates the figures of docs/shading.md with the project's commands.
# Run after `cargo build --release`.
set -euo pipefail
cd "$(dirname "$0")/.."
I=target/release/illum
D=docs/images/shading
mkdir -p $D
$I compare scenes/shading.toml --shading flat,gouraud,phong -o $D/methods.png
$I compare scenes/shading.toml --shading gouraud,phong --res 360x240 --model phong,cook-torrance -o $D/methods-models.png
$I compare scenes/interpolation.toml --interpolation perspective,screen -o $D/interpolation.png
$I compare scenes/shading.toml --renderer raster,direct --res 360x240 --spp 16 -o $D/raster-direct.png
$I compare scenes/shading.toml --shadows off,on --res 360x240 -o $D/shadows.png
for s in flat gouraud phong; do
  $I bench raster --shading $s --tessellation 36x72 --res 512x512 --frames 3 --out $D/peer-scene-$s.png | tail -1
done
