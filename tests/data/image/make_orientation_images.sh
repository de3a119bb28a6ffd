#!/usr/bin/env bash
# Regenerates the EXIF/TIFF orientation test files with oiiotool (openimageio-tools):
#
#   orientation_<n>.tif  (n = 1..8): the 5 x 3 grey picture D(u, v) = 10 + 20 u + 80 v as a
#                        viewer must show it, stored turned the way orientation n says, so
#                        that a reader which applies the tag gets D back;
#   orientation_6.jpg:   a 32 x 16 RGB picture of eight 8 x 8 blocks (red, green, blue,
#                        yellow / cyan, magenta, white, black) stored 16 x 32 with
#                        orientation 6, as phone cameras write portrait photos.
#
# The stored pixels are made from D by the inverse of each orientation (EXIF 2.3 Table 6 /
# TIFF 6.0 "Orientation"): 2 mirror, 3 turn 180, 4 flip, 5 transpose, 6 turn 90 degrees
# counter-clockwise, 7 transverse, 8 turn 90 degrees clockwise. `oiiotool --reorient` checks
# the result for every n but 5 and 7, which OpenImageIO 2.4 swaps (OpenImageIO issue 4661).
set -euo pipefail
cd "$(dirname "$0")"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

python3 - "$tmp" <<'PY'
import sys
d = bytes(10 + 20 * u + 80 * v for v in range(3) for u in range(5))
open(sys.argv[1] + "/d.pgm", "wb").write(b"P5\n5 3\n255\n" + d)
colours = [(255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 0),
           (0, 255, 255), (255, 0, 255), (255, 255, 255), (0, 0, 0)]
rgb = bytearray()
for v in range(16):
    for u in range(32):
        rgb += bytes(colours[(v // 8) * 4 + u // 8])
open(sys.argv[1] + "/blocks.ppm", "wb").write(b"P6\n32 16\n255\n" + bytes(rgb))
PY

declare -A inverse=([1]="" [2]="--flop" [3]="--rotate180" [4]="--flip" [5]="--transpose"
                    [6]="--rotate270" [7]="--transpose --rotate180" [8]="--rotate90")
for n in 1 2 3 4 5 6 7 8; do
  # shellcheck disable=SC2086  # the transform is a list of flags
  oiiotool --nosoftwareattrib "$tmp/d.pgm" ${inverse[$n]} --attrib Orientation "$n" \
    -d uint8 -o "orientation_$n.tif"
  if [ "$n" != 5 ] && [ "$n" != 7 ]; then
    oiiotool "orientation_$n.tif" --reorient -o "$tmp/back.pgm"
    cmp -s "$tmp/back.pgm" "$tmp/d.pgm" || { echo "orientation $n: wrong" >&2; exit 1; }
  fi
done
oiiotool --nosoftwareattrib "$tmp/blocks.ppm" --rotate270 --attrib Orientation 6 \
  --attrib jpeg:subsampling 4:4:4 --compression jpeg:100 -o orientation_6.jpg
echo "wrote orientation_{1..8}.tif and orientation_6.jpg"
