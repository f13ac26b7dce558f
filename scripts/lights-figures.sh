#!/usr/bin/env bash
# Regenerates the figures of docs/lights.md: scenes/lights.toml with all its
# lights, then with each light alone (the other [[light]] tables dropped and,
# except for the area light, the disk's emission set to 0), and the scenes
# that show area and environment lights. Run after `cargo build --release`.
set -euo pipefail
cd "$(dirname "$0")/.."
I=target/release/illum
D=docs/images/lights
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
mkdir -p $D

# only KIND FILE: scenes/lights.toml with the light KIND alone.
only() {
  python3 - "$1" scenes/lights.toml > "$2" <<'PY'
import re, sys
kind, text = sys.argv[1], open(sys.argv[2]).read()
blocks = re.split(r"(?m)^(?=\[\[?)", text)
out = []
for b in blocks:
    if b.startswith("[[light]]"):
        if re.search(r'^type = "%s"' % kind, b, re.M) is None:
            continue
    if kind != "area" and 'name = "disk-light"' in b:
        b = re.sub(r"(?m)^emission = .*$", "emission = 0", b)
    out.append(b)
print("".join(out), end="")
PY
}

$I render scenes/lights.toml -o $D/all.png --spp 64
for kind in point spot area directional ambient; do
  only $kind "$T/$kind.toml"
  # Each light alone is darker than all together: +1 EV except the brighter ones.
  ev=1; [ $kind = ambient ] && ev=3
  $I render "$T/$kind.toml" -o $D/$kind.png --res 400x200 --spp 64 --exposure $ev
done
$I render scenes/cook-vases.toml -o $D/cook-vases.png --spp 64
$I render scenes/cornell-box.toml --renderer direct -o $D/cornell-direct.png --spp 256
