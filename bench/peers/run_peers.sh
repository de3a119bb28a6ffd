#!/usr/bin/env bash
# framewarp against its peers on one 4096 x 4096 RGB picture with 10 constraints, all in one run:
# libvips mapim (with framewarp's own map), ImageMagick -distort Shepards and gdalwarp -tps (with
# control points taken from framewarp's deformed mesh), and a raw floor (cat of the same PPM bytes).
# Wall clock, best of $PEERS_RUNS (3). See README.md beside this file.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
work="${PEERS_WORK:-${TMPDIR:-/tmp}/framefield_peers}"
size="${PEERS_SIZE:-4096}"     # picture side in pixels; constraints are scaled by size / 4096
points="${PEERS_POINTS:-200}"  # control points for ImageMagick and GDAL
runs="${PEERS_RUNS:-3}"
slow=20                        # seconds: a tool this slow is run once, not $runs times
fw="$root/build/bin/framewarp"
export VIPS_WARNING=0
mkdir -p "$work"
cd "$work"

# 1. Peers from Debian packages (idempotent), framewarp from the project's build.
missing=()
for p in libvips-tools imagemagick gdal-bin openimageio-tools; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo=sudo
  echo "peers: installing ${missing[*]}"
  { $sudo apt-get update -qq &&
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"; } ||
    echo "peers: could not install ${missing[*]}; the peers that need them are skipped"
fi
[ -x "$fw" ] || { bash "$root/scripts/setup.sh" && bash "$root/scripts/build.sh"; }
# The real ImageMagick: `magick` (7) or `convert-im6.q16` (Debian 12), not a `convert` stand-in.
magick=""
for c in magick convert-im6.q16 convert; do
  if command -v "$c" >/dev/null && "$c" -version 2>/dev/null | grep -q "^Version: ImageMagick"; then
    magick="$c"; break
  fi
done

# 2. Test picture (gradient x checkerboard) and the 10 constraints of bench/warp/bench_warp.cpp.
s=$(awk -v n="$size" 'BEGIN { print n / 4096 }')
P() { awk -v s="$s" -v x="$1" -v y="$2" 'BEGIN { printf "[%g, %g]", x * s, y * s }'; }
R() { awk -v s="$s" -v r="$1" 'BEGIN { printf "%g", r * s }'; }
if [ ! -s in.ppm ] || ! head -c 20 in.ppm | grep -q "^$size $size$"; then
  oiiotool --pattern fill:topleft=1,0.2,0.2:topright=0.2,1,0.2:bottomleft=0.2,0.2,1:bottomright=1,1,0.2 \
    "${size}x${size}" 3 --pattern checker:width=$((size / 32)):height=$((size / 32)):color1=1,1,1:color2=0.35,0.35,0.35 \
    "${size}x${size}" 3 --mul -d uint8 -o in.ppm
fi
cat > c.json <<EOF
{"version": 1, "constraints": [
  {"point": $(P 800 800), "radius": $(R 300), "scale": [1.6, 1.6]},
  {"point": $(P 2000 700), "radius": $(R 280), "scale": [0.7, 0.7]},
  {"point": $(P 3200 800), "radius": $(R 320), "scale": [1.8, 0.8], "angle_deg": 30},
  {"point": $(P 800 2000), "radius": $(R 300), "scale": [1, 1], "shear": 0.4},
  {"point": $(P 2000 2000), "radius": $(R 250), "stretch": [[1.3, 0.1], [0.0, 1.1]]},
  {"point": $(P 3200 2000), "radius": $(R 260), "scale": [1.2, 0.9], "angle_deg": -45},
  {"polygon": [$(P 500 2900), $(P 1200 2900), $(P 1200 3500), $(P 500 3500)], "scale": [1.4, 1.0]},
  {"polygon": [$(P 1700 2900), $(P 2400 3000), $(P 2200 3600), $(P 1600 3400)], "scale": [0.8, 1.2]},
  {"stroke": [$(P 2800 2800), $(P 3200 3200), $(P 3600 3500)], "width": $(R 200),
   "scale": [1.0, 1.0], "scale_end": [1.6, 1.0]},
  {"point": $(P 2000 3800), "radius": $(R 150), "scale": [1.3, 1.3]}]}
EOF

# framewarp's map and mesh, once, untimed: the peers' inputs.
"$fw" in.ppm -c c.json -o fw.ppm --canvas source --map-out map.exr --mesh-out warped.obj -q
# Control points source -> deformed: every k-th mesh vertex (vt: u = x / w, v = 1 - y / h).
awk -v n="$points" -v w="$size" -v h="$size" '
  $1 == "v" { x[++nv] = $2; y[nv] = $3 }  $1 == "vt" { u[++nt] = $2; t[nt] = $3 }
  END { k = int((nv + n - 1) / n); for (i = 1; i <= nv; i += k)
          printf "%.3f %.3f %.3f %.3f\n", u[i] * w, (1 - t[i]) * h, x[i], y[i] }' warped.obj > cp.txt

# 3. Timings. best LABEL CMD...: best wall clock of $runs runs into secs[LABEL]; 1 on failure.
declare -A secs=() why=()
best() {
  local label=$1 b="" t0 t1 d i
  shift
  for ((i = 0; i < runs; i++)); do
    t0=$(date +%s.%N)
    "$@" > /dev/null 2> "$label.err" || { why[$label]="failed: $(tail -n 1 "$label.err")"; return 1; }
    t1=$(date +%s.%N)
    d=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')
    b=$(awk -v b="$b" -v d="$d" 'BEGIN { print (b == "" || d < b) ? d : b }')
    awk -v d="$d" -v s="$slow" 'BEGIN { exit !(d > s) }' && break
  done
  secs[$label]=$b
}

n=0; rm -f fw_stats_*.json vips.ppm magick.ppm gdal.tif small_*.png compare.png
fw_run() { n=$((n + 1)); "$fw" in.ppm -c c.json -o fw.ppm --canvas source --stats "fw_stats_$n.json" -q; }
floor_run() { cat in.ppm > copy.ppm; }
best framewarp fw_run
best floor floor_run
# Stages of the fastest framewarp run without file IO (sum of the --stats timings but "io").
read -r stages_s stages_txt < <(python3 - fw_stats_*.json <<'EOF'
import json, sys
t = min((json.load(open(f))["timings"] for f in sys.argv[1:]),
        key=lambda t: sum(v for k, v in t.items() if k != "io"))
print("%.3f" % sum(v for k, v in t.items() if k != "io"),
      " ".join("%s=%.3f" % (k, v) for k, v in t.items() if k != "io"))
EOF
)
secs[framewarp-no-io]=$stages_s

# (c) libvips mapim on framewarp's map: index = map - 0.5 (vips puts pixel centres on integers),
# NaN (outside the warp) -> -1000 (background). The conversion is not timed.
vips_prep() {
  oiiotool map.exr --subc 0.5 -d float -o map.tif && vips relational map.tif map.tif ok.v equal &&
    vips linear -- ok.v bg.v 0 -1000 && vips ifthenelse ok.v map.tif bg.v index.v && rm -f map.tif ok.v bg.v
}
if ! command -v vips > /dev/null; then why[vips]="vips not installed"
elif ! vips_prep 2> vips.err; then why[vips]="map conversion failed: $(tail -n 1 vips.err)"
else best vips vips mapim in.ppm vips.ppm index.v --interpolate bilinear || true
fi

# (d) ImageMagick Shepards, control points inline (Debian's policy.xml refuses @file arguments).
if [ -z "$magick" ]; then why[magick]="ImageMagick not installed"
else
  shepards=$(awk '{ printf "%s,%s %s,%s ", $1, $2, $3, $4 }' cp.txt)
  best magick "$magick" in.ppm -virtual-pixel black -distort Shepards "$shepards" magick.ppm || true
fi

# (e) GDAL thin plate spline on the same points as GCPs (pixel, line -> x, -y), via a VRT.
if ! command -v gdalwarp > /dev/null; then why[gdal]="gdal-bin not installed"
else
  read -ra gcps < <(awk '{ printf "-gcp %s %s %s %s ", $1, $2, $3, -$4 } END { print "" }' cp.txt)
  if ! gdal_translate -q -of VRT "${gcps[@]}" in.ppm in_gcp.vrt 2> gdal.err; then
    why[gdal]="gdal_translate failed: $(tail -n 1 gdal.err)"
  else
    best gdal gdalwarp -q -overwrite -tps -r bilinear -te 0 "-$size" "$size" 0 -ts "$size" "$size" \
      -wm 512 -multi -wo NUM_THREADS=ALL_CPUS -of GTiff in_gcp.vrt gdal.tif || true
  fi
fi

# 4. Table, size check, and a side-by-side picture (input, framewarp, vips, magick, gdal).
shape() { vipsheader -f width "$1" 2> /dev/null | tr '\n' x; vipsheader -f height "$1" 2> /dev/null | tr '\n' x
          vipsheader -f bands "$1" 2> /dev/null; }
# Mean absolute difference to framewarp's output, 0..255 (how alike the warps are, not a quality score).
diff_fw() { vips subtract fw.ppm "$1" d.v 2> /dev/null && vips abs d.v a.v && vips avg a.v | awk '{ printf "%.2f", $1 }'
            rm -f d.v a.v; }
declare -A out=([framewarp]=fw.ppm [framewarp-no-io]=fw.ppm [floor]=copy.ppm [vips]=vips.ppm
                [magick]=magick.ppm [gdal]=gdal.tif)
declare -A what=([framewarp]="framewarp end to end (PPM in/out)" [framewarp-no-io]="framewarp stages, no IO"
                 [floor]="floor: cat in.ppm > copy.ppm" [vips]="vips mapim, framewarp's map"
                 [magick]="$magick -distort Shepards, $(wc -l < cp.txt) pts"
                 [gdal]="gdalwarp -tps -r bilinear, $(wc -l < cp.txt) GCPs")
e2e=${secs[framewarp]} floor=${secs[floor]}
echo
echo "framewarp vs peers: ${size}x${size} RGB, 10 constraints, $(nproc) cores, best of $runs (runs over ${slow} s: once)"
echo "framewarp stages: $stages_txt"
printf "%-42s %9s %12s %10s  %-22s %s\n" tool seconds "x framewarp" "x floor" "output (${size}x${size}x3)" "mean |diff| to framewarp"
for t in framewarp framewarp-no-io floor vips magick gdal; do
  if [ -n "${secs[$t]:-}" ]; then
    got=$(shape "${out[$t]}"); ok=ok; [ "$got" = "${size}x${size}x3" ] || ok="WRONG SIZE"
    d=-; case $t in vips | magick | gdal) d=$(diff_fw "${out[$t]}"); d=${d:-?} ;; esac
    awk -v w="${what[$t]}" -v s="${secs[$t]}" -v e="$e2e" -v f="$floor" -v g="$got $ok" -v d="$d" \
      'BEGIN { printf "%-42s %9.3f %12.2f %10.2f  %-22s %s\n", w, s, s / e, s / f, g, d }'
  else
    printf "%-42s %9s  skipped: %s\n" "${what[$t]}" - "${why[$t]:-not run}"
  fi
done
if command -v vips > /dev/null; then
  small=()
  for f in in.ppm fw.ppm vips.ppm magick.ppm gdal.tif; do
    [ -s "$f" ] && vips resize "$f" "small_${f%.*}.png" 0.125 && small+=("small_${f%.*}.png")
  done
  vips arrayjoin "${small[*]}" compare.png --across "${#small[@]}" && echo "side by side (${small[*]}): $work/compare.png"
fi
