#!/usr/bin/env bash
# Fold-free deformation on surfaces: framequad --curvature --field-only over every shared
# mesh, once with each solver setting given, in the same run, and a table of flipped
# triangles, folded edges, E_d, status and deformation wall time, with the ratios of E_d
# and time to the first setting (the baseline).
#
#   bench/surface_folds/surface_folds.sh [FRAMEQUAD] [MESH_DIR] [TIMEOUT_S] -- "FLAGS A" "FLAGS B" ...
#
# Defaults: build/bin/framequad, ../shared/data/meshes, 600 s per run, settings
# "" (framequad's default, the paper's local/global iteration) and "--prevent-flips".
# A run that fails (exit != 0, e.g. no curved face) or times out is shown as such.
# Needs jq.
set -u
here=$(cd "$(dirname "$0")/../.." && pwd)
bin=${1:-$here/build/bin/framequad}
dir=${2:-$here/../shared/data/meshes}
limit=${3:-600}
shift $(( $# < 3 ? $# : 3 ))
[ "${1:-}" = "--" ] && shift
settings=("$@")
[ ${#settings[@]} -eq 0 ] && settings=("" "--prevent-flips")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf '%-20s %-16s %7s %6s %7s %8s %-14s %6s %8s %6s %6s\n' mesh setting faces flips folded E_d status iters deform_s E_d/b t/b
for mesh in "$dir"/*.off "$dir"/*.obj "$dir"/*.ply; do
  [ -f "$mesh" ] || continue
  name=$(basename "$mesh")
  base_e=""; base_t=""
  for i in "${!settings[@]}"; do
    s=${settings[$i]}
    label=${s:-default}
    out=$tmp/s$i.json
    rm -f "$out"
    # shellcheck disable=SC2086
    timeout "$limit" "$bin" "$mesh" --curvature --field-only -q --stats "$out" $s \
      >"$tmp/log" 2>&1
    rc=$?
    if [ $rc -ne 0 ] || [ ! -f "$out" ]; then
      why="exit $rc"; [ $rc -eq 124 ] && why="timeout ${limit}s"
      printf '%-20s %-16s %s: %s\n' "$name" "$label" "$why" "$(head -c 80 "$tmp/log" | tr '\n' ' ')"
      continue
    fi
    read -r faces flips folded ed status iters t < <(jq -r \
      '[.faces, .flipped_triangles, (.folded_edges // "-"), .E_d, (.status // "-"), .iterations, .timings.deform] | @tsv' "$out")
    if [ -z "$base_e" ]; then base_e=$ed; base_t=$t; fi
    re=$(awk -v a="$ed" -v b="$base_e" 'BEGIN { if (b > 0) printf "%.3f", a / b; else print "-" }')
    rt=$(awk -v a="$t" -v b="$base_t" 'BEGIN { if (b > 0) printf "%.2f", a / b; else print "-" }')
    printf '%-20s %-16s %7d %6d %7s %8.4f %-14s %6d %8.2f %6s %6s\n' "$name" "$label" "$faces" "$flips" \
      "$folded" "$ed" "$status" "$iters" "$t" "$re" "$rt"
  done
done
