#!/usr/bin/env bash
# framewarp over a list of images with GNU parallel, one framewarp per image, on this machine
# or on several (set SSHLOGIN to parallel's --sshlogin value, e.g. "8/host1,8/host2,:"; the
# paths must be the same there). Blank lines and '#' comments in the list are skipped.
# Resumable: images whose outputs all exist are skipped (framewarp writes each output whole or
# not at all), so a rerun finishes the rest. Exits non-zero if any image failed.
#
#   scripts/warp_parallel.sh LIST 'out/{stem}.png' -c c.json [flags]
#
# The framewarp used is $FRAMEWARP, else the one on PATH; JOBS sets parallel's --jobs.
set -euo pipefail

if [ $# -lt 2 ]; then
  echo "usage: $0 LIST OUTPUT_PATTERN [framewarp flags...]" >&2
  exit 1
fi
if ! command -v parallel > /dev/null; then
  echo "$0: GNU parallel is not installed (apt-get install parallel)" >&2
  exit 1
fi
list=$1
output=$2
shift 2
args=(--will-cite --halt never -q -I @@)
if [ -n "${SSHLOGIN:-}" ]; then args+=(--sshlogin "$SSHLOGIN"); fi
if [ -n "${JOBS:-}" ]; then args+=(--jobs "$JOBS"); fi
# -I @@: parallel's own {} strings would clash with framewarp's {stem} fields.
grep -v -E '^[[:space:]]*(#|$)' "$list" |
  parallel "${args[@]}" "${FRAMEWARP:-framewarp}" @@ -o "$output" --skip-existing "$@"
