#!/usr/bin/env bash
# Fold-free deformation on surfaces, every solver setting given measured in the same run.
#
#   bench/surface_folds/surface_folds.sh [FRAMEQUAD] [MESH_DIR] [TIMEOUT_S] -- "FLAGS A" "FLAGS B" ...
#     framequad --curvature --field-only over every mesh of MESH_DIR, once per setting: a
#     table of flipped triangles, folded edges, E_d, status, iterations and deformation
#     wall time (--stats timings.deform), with the ratios of E_d and time to the first
#     setting (the baseline), and what the default's fold repair solved again (the faces
#     of its region, "whole mesh", or - where nothing folded). A run that fails (exit != 0, e.g. no curved face) or times
#     out is shown as such.
#   bench/surface_folds/surface_folds.sh --target [FRAMEQUAD] [DATA_DIR] -- "FLAGS A" ...
#     bumpy_cube with the reference constraints (DATA_DIR/fields, DATA.md): for growing N,
#     --iterations N --tolerance 0 until E_d <= 0.040; that N, its figures and the ratio of
#     its deformation time to the baseline's.
#
# RUNS=N (environment): every setting N times over, in turn, each with its shortest
# deformation time (the figures of a setting are the same every run).
# Defaults: build/bin/framequad, ../shared/data/meshes (--target: ../shared/data), 600 s
# per run, settings "" (framequad's default: the paper's local/global iteration, repaired
# fold-free where it folds) and "--prevent-flips"; "--allow-flips" is the paper's
# iteration alone. Needs jq.
set -u
here=$(cd "$(dirname "$0")/../.." && pwd)
target=0
[ "${1:-}" = "--target" ] && { target=1; shift; }
args=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do args+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
settings=("$@")
[ ${#settings[@]} -eq 0 ] && settings=("" "--prevent-flips")
bin=${args[0]:-$here/build/bin/framequad}
limit=${args[2]:-600}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ratio() { awk -v a="$1" -v b="$2" -v f="$3" 'BEGIN { if (b > 0) printf f, a / b; else print "-" }'; }

if [ $target -eq 1 ]; then
  data=${args[1]:-$here/../shared/data}
  printf '%-16s %6s %8s %6s %7s %9s %6s\n' setting iters E_d flips folded deform_s t/b
  base=""
  for s in "${settings[@]}"; do
    found=0
    for n in 4 6 8 10 12 15 20 25 30 40 50 60 80 100; do
      # shellcheck disable=SC2086
      "$bin" "$data/meshes/bumpy_cube.off" -c "$data/fields/bumpy_cube_frame_constraints.txt" \
        --field-only -q --iterations "$n" --tolerance 0 --stats "$tmp/s.json" $s || exit 1
      read -r ed flips folded t < <(jq -r \
        '[.E_d, .flipped_triangles, .folded_edges, .timings.deform] | @tsv' "$tmp/s.json")
      if awk -v e="$ed" 'BEGIN { exit !(e <= 0.040) }'; then found=1; break; fi
    done
    if [ $found -eq 0 ]; then printf '%-16s not reached in 100 iterations\n' "${s:-default}"; continue; fi
    [ -z "$base" ] && base=$t
    printf '%-16s %6d %8.4f %6d %7d %9.2f %6s\n' "${s:-default}" "$n" "$ed" "$flips" "$folded" \
      "$t" "$(ratio "$t" "$base" "%.2f")"
  done
  exit 0
fi

dir=${args[1]:-$here/../shared/data/meshes}
runs=${RUNS:-1}
printf '%-20s %-16s %7s %6s %7s %8s %-14s %6s %8s %6s %6s %s\n' mesh setting faces flips folded E_d status iters deform_s E_d/b t/b repair
for mesh in "$dir"/*.off "$dir"/*.obj "$dir"/*.ply; do
  [ -f "$mesh" ] || continue
  name=$(basename "$mesh")
  declare -A best=() row=() fail=()
  # The settings in turn, RUNS times over (so that a change of load hits them alike);
  # each keeps its shortest deformation time.
  for ((run = 1; run <= runs; run++)); do
    for i in "${!settings[@]}"; do
      s=${settings[$i]}
      out=$tmp/s$i.json
      rm -f "$out"
      # shellcheck disable=SC2086
      timeout "$limit" "$bin" "$mesh" --curvature --field-only -q --stats "$out" $s \
        >"$tmp/log" 2>&1
      rc=$?
      if [ $rc -ne 0 ] || [ ! -f "$out" ]; then
        why="exit $rc"; [ $rc -eq 124 ] && why="timeout ${limit}s"
        fail[$i]="$why: $(head -c 80 "$tmp/log" | tr '\n' ' ')"
        continue
      fi
      read -r faces flips folded ed status iters t repair < <(jq -r \
        '[.faces, .flipped_triangles, (.folded_edges // "-"), .E_d, (.status // "-"), .iterations, .timings.deform,
          (if .fold_repair == null then "-" elif .fold_repair.local then "\(.fold_repair.region_faces)_faces" else "whole_mesh" end)] | @tsv' "$out")
      row[$i]="$faces $flips $folded $ed $status $iters $repair"
      if [ -z "${best[$i]:-}" ] || awk -v a="$t" -v b="${best[$i]}" 'BEGIN { exit !(a < b) }'; then
        best[$i]=$t
      fi
    done
  done
  base_e=""; base_t=""
  for i in "${!settings[@]}"; do
    label=${settings[$i]:-default}
    if [ -z "${row[$i]:-}" ]; then
      printf '%-20s %-16s %s\n' "$name" "$label" "${fail[$i]}"
      continue
    fi
    read -r faces flips folded ed status iters repair <<<"${row[$i]}"
    t=${best[$i]}
    if [ -z "$base_e" ]; then base_e=$ed; base_t=$t; fi
    printf '%-20s %-16s %7d %6d %7s %8.5f %-14s %6d %8.2f %6s %6s %s\n' "$name" "$label" "$faces" \
      "$flips" "$folded" "$ed" "$status" "$iters" "$t" "$(ratio "$ed" "$base_e" "%.3f")" \
      "$(ratio "$t" "$base_t" "%.2f")" "${repair//_/ }"
  done
  unset best row fail
done
