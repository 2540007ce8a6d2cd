#!/usr/bin/env bash
# Writes the field scenes' terrains into scenes/generated/ unless they exist: field200.pcd
# (scenes/field200.yaml), generated hills, 200 x 200 m at 100 points/m^2, shifted to a UTM-like
# frame; the same hills as a 5 cm GeoTIFF in UTM 32N, field200-5cm.tif (scenes/field200-dem.yaml);
# and rugged fields from the authors' clouds (issue 32), mountain-8x8.pcd and desert-8x8.pcd
# (scenes/field-mountain.yaml, scenes/field-desert.yaml): each cloud tiled 8 x 8 with mirrored
# copies (`uneven scene tile`), turned by 0.6 rad and moved to UTM-like coordinates.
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
shared=${UNEVEN_SHARED_DIR:-$root/../shared}
for cloud in mountain desert; do
  tiled=$root/scenes/generated/$cloud-8x8.pcd
  if [ ! -s "$tiled" ]; then
    "$uneven" scene tile --terrain "$shared/scenes/$cloud.pcd" --tiles 8,8 --rotate 0.6 \
      --origin 600000,5000000,300 --out "$tiled"
  fi
done
if [ -s "$out" ]; then
  echo "make_field_scene: $out exists"
  exit 0
fi
"$uneven" scene generate --kind hills --seed 1 --size 200 --density 100 \
  --origin 600000,5000000,250 --out "$out"
