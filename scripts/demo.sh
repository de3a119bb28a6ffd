#!/usr/bin/env bash
# Installs what is missing, builds, and warps a bundled sample photo:
# images/astronaut.png with images/astronaut_magnify.json -> out/astronaut_warped.png
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh" -DFRAMEFIELD_BUILD_TESTS=OFF -DFRAMEFIELD_BUILD_BENCH=OFF
mkdir -p "$root/out"
"$root/build/bin/framewarp" "$root/images/astronaut.png" -c "$root/images/astronaut_magnify.json" \
  -o "$root/out/astronaut_warped.png" --hatch "$root/out/astronaut_field.png" \
  --mesh-out "$root/out/astronaut_warped.obj" --stats "$root/out/astronaut_stats.json" -v
echo "demo: wrote $root/out/astronaut_warped.png (and _field.png, _field_warped.png, .obj, _stats.json)"
