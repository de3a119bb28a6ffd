#!/usr/bin/env bash
# framewarp over many images: batch mode against one process per image, against xargs -P and
# against GNU parallel, on the same files in the same run, plus the start-up of one small job
# against ImageMagick's `convert -distort SRT` when it is installed.
#
#   bash bench/batch/bench_batch.sh [BUILD_DIR] [SMALL=100] [LARGE=20] [LARGE_SIZE=4096]
#
# Small set: SMALL 600x400 PNG pictures, one constraints file (a clip: same
# size, same constraints, so batch mode solves once). Large set: LARGE LARGE_SIZE^2 PPM pictures.
# Every figure is the best of 3 runs; images per second and ratios to batch mode are printed.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
small=${2:-100}
large=${3:-20}
large_size=${4:-4096}
fw="$build/bin/framewarp"
[ -x "$fw" ] || { echo "no $fw: build first" >&2; exit 1; }
work=$(mktemp -d "${TMPDIR:-/tmp}/bench_batch.XXXXXX")
trap 'rm -rf "$work"' EXIT
cores=$(nproc)

# The inputs: noise pictures (incompressible, like photos), written by a few lines of Python.
python3 - "$root" "$work" "$small" "$large" "$large_size" <<'PY'
import os, struct, sys, zlib, random
root, work, small, large, size = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
os.makedirs(f"{work}/small", exist_ok=True); os.makedirs(f"{work}/large", exist_ok=True)
def png(path, w, h, rows):
    def chunk(t, d): return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    raw = b"".join(b"\0" + r for r in rows)
    open(path, "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                           + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))
rnd = random.Random(1)
base = bytes(rnd.randrange(256) for _ in range(4096))
for i in range(small):
    rows = [base[(y * 7 + i * 13) % 2000:][:1800] for y in range(400)]
    png(f"{work}/small/p{i:03d}.png", 600, 400, rows)
for i in range(large):
    with open(f"{work}/large/q{i:02d}.ppm", "wb") as f:
        f.write(f"P6\n{size} {size}\n255\n".encode())
        row = bytes(((x * 5 + i * 31) & 255) for x in range(size * 3))
        for y in range(size):
            f.write(row[y % 3:] + row[:y % 3])
PY
cat > "$work/c_small.json" <<'JSON'
{"version": 1, "constraints": [{"point": [300, 200], "radius": 80, "scale": [1.4, 1.4]},
 {"point": [120, 300], "radius": 50, "scale": [1.0, 0.7]}]}
JSON
half=$((large_size / 2))
cat > "$work/c_large.json" <<JSON
{"version": 1, "constraints": [{"point": [$half, $half], "radius": $((large_size / 6)), "scale": [1.4, 1.4]}]}
JSON

best() {  # best of 3 wall-clock seconds of "$@"
  local b=""
  for _ in 1 2 3; do
    rm -rf "$work/out" && mkdir -p "$work/out"
    local s e
    s=$(date +%s.%N); "$@" > /dev/null 2>&1; e=$(date +%s.%N)
    b=$(python3 -c "t=$e-$s; b='$b'; print(t if not b or t < float(b) else b)")
  done
  echo "$b"
}

report() {  # name set count seconds baseline
  python3 -c "n=$3; t=$4; base=$5; print(f'{\"$1\":<28} {\"$2\":<6} {t:8.2f} s {n/t:8.2f} images/s {t/base:6.2f}x batch')"
}

for set in small large; do
  ext=png; [ "$set" = large ] && ext=ppm
  out_ext=$ext
  ls "$work/$set"/*.$ext > "$work/$set.txt"
  n=$(wc -l < "$work/$set.txt")
  c="$work/c_$set.json"
  t_batch=$(best "$fw" --list "$work/$set.txt" -c "$c" -o "$work/out/{stem}.$out_ext" -q)
  t_proc=$(best bash -c "while read -r f; do '$fw' \"\$f\" -c '$c' -o \"$work/out/\$(basename \"\${f%.*}\").$out_ext\" -q; done < '$work/$set.txt'")
  t_xargs=$(best bash -c "xargs -P $cores -I@ '$fw' @ -c '$c' -o '$work/out/{stem}.$out_ext' -q < '$work/$set.txt'")
  echo "$set set: $n images, $cores cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
  report "batch (--list)" "$set" "$n" "$t_batch" "$t_batch"
  report "one process per image" "$set" "$n" "$t_proc" "$t_batch"
  report "xargs -P $cores" "$set" "$n" "$t_xargs" "$t_batch"
  if command -v parallel > /dev/null; then
    t_par=$(best parallel --will-cite -q -I@@ "$fw" @@ -c "$c" -o "$work/out/{stem}.$out_ext" -q :::: "$work/$set.txt")
    report "GNU parallel" "$set" "$n" "$t_par" "$t_batch"
  fi
done

# Start-up: one small PNG job against ImageMagick's simplest distort, best of 5 each.
one="$work/small/p000.png"
t_one=$(for _ in 1 2 3 4 5; do s=$(date +%s.%N); "$fw" "$one" -c "$work/c_small.json" -o "$work/one.png" -q; e=$(date +%s.%N); python3 -c "print($e-$s)"; done | sort -n | head -1)
echo "one 600x400 PNG job: framewarp $t_one s (best of 5)"
if command -v convert > /dev/null && convert -version 2>/dev/null | grep -q ImageMagick; then
  t_im=$(for _ in 1 2 3 4 5; do s=$(date +%s.%N); convert "$one" -distort SRT 1.2,10 "$work/im.png"; e=$(date +%s.%N); python3 -c "print($e-$s)"; done | sort -n | head -1)
  echo "one 600x400 PNG job: convert -distort SRT $t_im s (best of 5), ratio $(python3 -c "print(f'{$t_one/$t_im:.2f}')")"
else
  echo "ImageMagick is not installed: no start-up comparison (apt-get install imagemagick)"
fi
