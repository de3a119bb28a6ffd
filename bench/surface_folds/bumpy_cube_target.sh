#!/usr/bin/env bash
# Time to reach E_d <= 0.040 on bumpy_cube with the reference constraints (DATA.md), for
# each solver setting given (default: "", framequad's default, the paper's local/global
# iteration, as the baseline, and "--prevent-flips", the fold-free one), in the
# same run: framequad --field-only --iterations N --tolerance 0 for growing N, the
# first N that reaches the target, its E_d, flips, folded edges, deformation wall time
# (--stats timings.deform) and the ratio of that time to the baseline's.
#
#   bench/surface_folds/bumpy_cube_target.sh [FRAMEQUAD] [SHARED_DATA_DIR] -- "FLAGS A" ...
set -u
here=$(cd "$(dirname "$0")/../.." && pwd)
bin=${1:-$here/build/bin/framequad}
data=${2:-$here/../shared/data}
shift $(( $# < 2 ? $# : 2 ))
[ "${1:-}" = "--" ] && shift
settings=("$@")
[ ${#settings[@]} -eq 0 ] && settings=("" "--prevent-flips")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf '%-16s %6s %8s %6s %7s %9s %6s\n' setting iters E_d flips folded deform_s t/b
base=""
for s in "${settings[@]}"; do
  label=${s:-default}
  found=0
  for n in 4 6 8 10 12 15 20 25 30 40 50 60 80 100; do
    # shellcheck disable=SC2086
    "$bin" "$data/meshes/bumpy_cube.off" -c "$data/fields/bumpy_cube_frame_constraints.txt" \
      --field-only -q --iterations "$n" --tolerance 0 --stats "$tmp/s.json" $s || exit 1
    read -r ed flips folded t < <(jq -r '[.E_d, .flipped_triangles, .folded_edges, .timings.deform] | @tsv' "$tmp/s.json")
    if awk -v e="$ed" 'BEGIN { exit !(e <= 0.040) }'; then found=1; break; fi
  done
  if [ $found -eq 0 ]; then printf '%-16s not reached in 100 iterations\n' "$label"; continue; fi
  [ -z "$base" ] && base=$t
  printf '%-16s %6d %8.4f %6d %7d %9.2f %6.2f\n' "$label" "$n" "$ed" "$flips" "$folded" "$t" \
    "$(awk -v a="$t" -v b="$base" 'BEGIN { print a / b }')"
done
