#!/bin/sh
# Regenerates the README's 2D cross-hatching pictures, docs/images/*_hatch.jpg and
# *_hatch_warped.jpg: framewarp --hatch on the bundled samples, scaled to 280 px high
# (the warped ones over white). Needs framewarp built and oiiotool.
#
#   bench/pictures/hatch_images.sh [bin_dir (build/bin)] [output_dir (docs/images)]
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${1:-$root/build/bin}
out=${2:-$root/docs/images}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for sample in coffee.png:coffee_anisotropic astronaut.png:astronaut_magnify; do
  image=${sample%%:*}
  name=${sample#*:}
  "$bin/framewarp" "$root/images/$image" -c "$root/images/$name.json" -o "$tmp/$name.png" \
    --hatch "$tmp/${name}_hatch.png" -q
  oiiotool "$tmp/${name}_hatch.png" --resize 0x280 --ch 0,1,2 -o "$out/${name}_hatch.jpg"
  oiiotool "$tmp/${name}_hatch_warped.png" --resize 0x280 -o "$tmp/small.png"
  oiiotool "$tmp/small.png" --pattern constant:color=1,1,1,1 "{TOP.width}x{TOP.height}" 4 \
    --over --ch 0,1,2 -o "$out/${name}_hatch_warped.jpg"
  echo "$out/${name}_hatch.jpg, $out/${name}_hatch_warped.jpg"
done
