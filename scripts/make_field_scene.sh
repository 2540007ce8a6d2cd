#!/usr/bin/env bash
# Writes scenes/generated/field200.pcd (the terrain of scenes/field200.yaml) unless it exists:
# generated hills, 200 x 200 m at 100 points/m^2, shifted to a UTM-like frame; and the same hills
# as a 5 cm GeoTIFF in UTM 32N, scenes/generated/field200-5cm.tif (scenes/field200-dem.yaml).
# Usage: scripts/make_field_scene.sh [UNEVEN_BINARY]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
uneven=${1:-$root/build/uneven}
out=$root/scenes/generated/field200.pcd
dem=$root/scenes/generated/field200-5cm.tif
mkdir -p "$(dirname "$out")"
if [ ! -s "$dem" ]; then
  "$uneven" scene generate --kind hills --seed 1 --size 200 --density 400 \
    --origin 600000,5000000,250 --epsg 32632 --out "$dem"
fi
if [ -s "$out" ]; then
  echo "make_field_scene: $out exists"
  exit 0
fi
"$uneven" scene generate --kind hills --seed 1 --size 200 --density 100 \
  --origin 600000,5000000,250 --out "$out"
