#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang, with ASan + UBSan + float-cast-overflow) in
# build-fuzz/ and runs each for a bounded time, starting from its seed corpus.
#
#   bash tests/fuzz/run.sh                 # every harness, 60 s each
#   FUZZ_SECONDS=300 bash tests/fuzz/run.sh fuzz_mesh_obj fuzz_pnm
#
# FUZZ_SECONDS  seconds per harness (default 60)
# FUZZ_JOBS     build jobs (default: the number of cores)
# FUZZ_SKIP_INSTALL=1  do not install missing packages (clang, libclang-rt-14-dev)
#
# First every saved input under tests/fuzz/regressions/<harness>/ is run once; then the
# harness fuzzes, with its corpus kept in build-fuzz/corpus/<harness>. A crash, sanitizer
# report, leak, timeout (10 s) or out-of-memory (2 GB) is saved as
# build-fuzz/artifacts/<harness>-<kind>-<hash>. The script ends non-zero if any harness
# failed, after running all of them.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$root/build-fuzz"
seconds="${FUZZ_SECONDS:-60}"
jobs="${FUZZ_JOBS:-$(nproc 2>/dev/null || echo 2)}"
all=(fuzz_mesh_obj fuzz_mesh_off fuzz_mesh_ply fuzz_constraints_3d_text fuzz_constraints_3d_json
     fuzz_constraints_2d fuzz_pnm fuzz_warp_map)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")

# clang and its runtimes (libFuzzer, ASan, UBSan) from Debian, if missing.
[ "${FUZZ_SKIP_INSTALL:-0}" = 1 ] || bash "$root/scripts/setup.sh" clang libclang-rt-14-dev

set -e
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DFRAMEFIELD_BUILD_FUZZERS=ON "-DFRAMEFIELD_SANITIZE=address;undefined;float-cast-overflow" \
  -DFRAMEFIELD_BUILD_TESTS=OFF -DFRAMEFIELD_BUILD_APPS=OFF -DFRAMEFIELD_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j "$jobs" --target "${targets[@]}"
set +e

# Seeds: the repository's own small files of each format.
seeds() {
  case "$1" in
    fuzz_mesh_obj) ls "$root"/tests/data/mesh/*.obj ;;
    fuzz_mesh_off) ls "$root"/tests/data/mesh/*.off ;;
    fuzz_mesh_ply) ls "$root"/tests/data/mesh/*.ply ;;
    fuzz_constraints_2d) ls "$root"/images/*.json "$root"/tests/data/image/*.json ;;
    fuzz_constraints_3d_text) ls "$root"/tests/fuzz/seeds/constraints_3d_text/* ;;
    fuzz_constraints_3d_json) ls "$root"/tests/fuzz/seeds/constraints_3d_json/* ;;
    fuzz_pnm) ls "$root"/tests/fuzz/seeds/pnm/* ;;
    fuzz_warp_map) ls "$root"/tests/fuzz/seeds/warp_map/* ;;
  esac
}

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
export FUZZ_TMPDIR="$build/tmp"
mkdir -p "$build/artifacts" "$build/tmp"
failed=()
for t in "${targets[@]}"; do
  exe="$build/fuzz/$t"
  corpus="$build/corpus/$t"
  mkdir -p "$corpus"
  seeds "$t" | while read -r f; do cp -n "$f" "$corpus/" 2>/dev/null; done
  limits=(-timeout=10 -rss_limit_mb=2048 -max_len=65536)
  reg="$root/tests/fuzz/regressions/$t"
  if [ -d "$reg" ] && [ -n "$(ls -A "$reg")" ]; then
    echo "== $t: regression inputs"
    for f in "$reg"/*; do
      if "$exe" "${limits[@]}" "$f" >"$build/artifacts/$t-regression.log" 2>&1; then
        echo "   ok      $(basename "$f")"
      else
        echo "   FAILED  $(basename "$f") (log: build-fuzz/artifacts/$t-regression.log)"
        failed+=("$t:$(basename "$f")")
      fi
    done
  fi
  echo "== $t: fuzzing for $seconds s"
  if "$exe" "${limits[@]}" -max_total_time="$seconds" -print_final_stats=1 \
      -artifact_prefix="$build/artifacts/$t-" "$corpus" >"$build/artifacts/$t.log" 2>&1; then
    echo "   ok ($(grep -E 'stat::number_of_executed_units' "$build/artifacts/$t.log" | awk '{print $2}') runs)"
  else
    echo "   FAILED: see build-fuzz/artifacts/$t.log"
    grep -E "ERROR|SUMMARY|Test unit written" "$build/artifacts/$t.log" | head -5 | sed 's/^/   /'
    failed+=("$t")
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: failed: ${failed[*]}"
  exit 1
fi
echo "fuzz: all ${#targets[@]} harnesses ran ${seconds} s without a finding"
