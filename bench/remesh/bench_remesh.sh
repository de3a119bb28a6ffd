#!/usr/bin/env bash
# The paper's Table 1 columns for framequad's quad remeshing, one row per mesh: per-stage
# seconds (from --stats), quads, E_d, E_q, edge alignment, and the Hausdorff error against
# --uniform at the same number of quads (issue 8: the frame-field mesh should be lower where
# the curvature varies). Also the Stanford bunny subdivided 1-to-4 twice (bunny_npm, 3674 ->
# 58784 triangles, midpoint subdivision, made here), the size of the reference's 300-440 s
# case (issue 8: ours under 20 s).
#
# usage: bash bench/remesh/bench_remesh.sh [build dir (build)] [mesh ...]
# Meshes are looked for in meshes/ and then in $FRAMEFIELD_SHARED_DATA_DIR/meshes
# (default ../shared/data/meshes). A run that fails prints its exit code and message.
set -u
here="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-build}"
shift || true
bin="$build/bin/framequad"
[ -x "$bin" ] || { echo "no $bin: build the framequad target first" >&2; exit 1; }
shared="${FRAMEFIELD_SHARED_DATA_DIR:-$here/../shared/data}/meshes"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
meshes=("$@")
[ ${#meshes[@]} -gt 0 ] || meshes=(bumpy_cube fandisk bunny_npm rocker_arm camelhead three_peaks bunny_x16)

# Midpoint 1-to-4 subdivision of an OFF file, twice.
subdivide() {
  python3 - "$1" "$2" <<'PY'
import sys
lines = [l.split() for l in open(sys.argv[1]) if l.strip() and not l.startswith('#')]
nv, nf = int(lines[1][0]), int(lines[1][1])
V = [list(map(float, l[:3])) for l in lines[2:2 + nv]]
F = [list(map(int, l[1:4])) for l in lines[2 + nv:2 + nv + nf]]
for _ in range(2):
    mid, G = {}, []
    def m(a, b):
        k = (min(a, b), max(a, b))
        if k not in mid:
            mid[k] = len(V)
            V.append([(V[a][i] + V[b][i]) / 2 for i in range(3)])
        return mid[k]
    for a, b, c in F:
        ab, bc, ca = m(a, b), m(b, c), m(c, a)
        G += [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]
    F = G
with open(sys.argv[2], 'w') as o:
    o.write('OFF\n%d %d 0\n' % (len(V), len(F)))
    o.writelines('%.9g %.9g %.9g\n' % tuple(v) for v in V)
    o.writelines('3 %d %d %d\n' % tuple(f) for f in F)
PY
}

field() {
  case "$1" in
    bumpy_cube) echo "-c $here/meshes/bumpy_cube_frame_constraints.txt" ;;
    *) echo "--curvature" ;;
  esac
}

find_mesh() {
  if [ "$1" = bunny_x16 ]; then
    [ -f "$tmp/bunny_x16.off" ] || subdivide "$(find_mesh bunny_npm)" "$tmp/bunny_x16.off"
    echo "$tmp/bunny_x16.off"
  elif [ -f "$here/meshes/$1.off" ]; then echo "$here/meshes/$1.off"
  else echo "$shared/$1.off"; fi
}

get() { python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

printf '%-12s %6s %5s %7s | %6s %6s %6s %6s %6s %6s | %5s %5s %5s | %6s %6s %s\n' mesh faces quads E_d \
  interp deform cross param extract cpu E_q align irreg Hd_max Hd_uni "(Hausdorff %, frame vs uniform at the same quads)"
for name in "${meshes[@]}"; do
  mesh="$(find_mesh "$name")"
  s="$tmp/$name.json"
  err=$("$bin" "$mesh" $(field "$name") -o "$tmp/$name.obj" --stats "$s" -q 2>&1)
  code=$?
  if [ $code -ne 0 ]; then
    printf '%-12s failed (exit %s): %s\n' "$name" "$code" "$err"
    continue
  fi
  t="j['timings']"
  row=$(get "$s" "'%6d %5d %7.4f | %6.2f %6.2f %6.2f %6.2f %6.2f %6.2f | %5.3f %5.2f %5d' % (j['faces'], j['quads'], j['E_d'], $t['interpolate'], $t['deform'], $t['cross'], $t['parametrize'], $t['extract'], $t['cpu'], j['frame_fit_error'], j['edge_alignment_deg'], j['irregular_vertices'])")
  hd=$(get "$s" "j['hausdorff_percent']['max']")
  q=$(get "$s" "j['quads']")
  u="$tmp/${name}_u.json"
  if "$bin" "$mesh" $(field "$name") --uniform --quads "$q" -o "$tmp/${name}_u.obj" --stats "$u" \
    -q 2>"$tmp/${name}_u.err"; then
    hu=$(get "$u" "j['hausdorff_percent']['max']")
    qu=$(get "$u" "j['quads']")
  else
    hu=nan; qu="failed: $(cut -c1-80 "$tmp/${name}_u.err")"
  fi
  printf '%-12s %s | %6.3f %6.3f (uniform: %s quads)\n' "$name" "$row" "$hd" "$hu" "$qu"
done
