#!/usr/bin/env bash
# One task of a Slurm array job over a list of images: the task takes every COUNT-th path of
# the list (blank lines and '#' comments skipped), from its own offset, and warps them with
# framewarp's batch mode on the cores Slurm gave it. Resumable: images whose outputs all exist
# are skipped (framewarp writes each output whole or not at all), so a rerun finishes the rest.
#
#   sbatch --array=0-15 --cpus-per-task=8 scripts/warp_slurm.sh LIST 'out/{stem}.png' -c c.json [flags]
#
# Use {stem} or {name} in the output names ({index} counts within the task's slice). The
# framewarp used is $FRAMEWARP, else the one on PATH.
#SBATCH --job-name=framewarp
set -euo pipefail

if [ $# -lt 2 ]; then
  echo "usage: $0 LIST OUTPUT_PATTERN [framewarp flags...]" >&2
  exit 1
fi
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ] || [ -z "${SLURM_ARRAY_TASK_COUNT:-}" ]; then
  echo "$0: SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT are not set: submit with sbatch --array" >&2
  exit 1
fi
list=$1
output=$2
shift 2
task=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))
count=$SLURM_ARRAY_TASK_COUNT
if [ "$task" -lt 0 ] || [ "$task" -ge "$count" ]; then
  echo "$0: task $SLURM_ARRAY_TASK_ID is outside the array of $count tasks" >&2
  exit 1
fi

slice=$(mktemp "${TMPDIR:-/tmp}/framewarp-slice.XXXXXX")
trap 'rm -f "$slice"' EXIT
awk -v task="$task" -v count="$count" \
  '/^[[:space:]]*$/ || /^[[:space:]]*#/ { next } { if (k++ % count == task) print }' "$list" > "$slice"
if [ ! -s "$slice" ]; then
  echo "$0: task $task of $count has no image" >&2
  exit 0
fi
"${FRAMEWARP:-framewarp}" --list "$slice" -o "$output" --skip-existing --keep-going \
  --jobs "${SLURM_CPUS_PER_TASK:-0}" "$@"
