#!/usr/bin/env bash
# Installs what is missing, builds everything (Release) and runs the whole test suite;
# then builds the test suite again with AddressSanitizer, UndefinedBehaviorSanitizer and
# float-cast-overflow (build-asan/, -O1 with debug info and Eigen's assertions) and runs it
# there, apps included: the tests that run framewarp and framequad run the sanitized ones.
#
# FRAMEFIELD_SKIP_SANITIZERS=1 skips the second stage for a quick local run; it is ignored
# under CI (CI=true), where both stages always run.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(nproc 2>/dev/null || echo 2)"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh" -DFRAMEFIELD_BUILD_TESTS=ON

# Runs ctest in $1, its log in $1/ctest.log; prints ctest's summary line; returns its status.
run_ctest() {
  (cd "$1" && ctest --output-on-failure -j "$jobs" 2>&1 | tee ctest.log; exit "${PIPESTATUS[0]}")
}

status=0
start=$SECONDS
run_ctest "$root/build" || status=$?
echo "test.sh: release stage $((SECONDS - start)) s"

if [ "${FRAMEFIELD_SKIP_SANITIZERS:-0}" = 1 ] && [ -z "${CI:-}" ]; then
  echo "test.sh: sanitizer stage skipped (FRAMEFIELD_SKIP_SANITIZERS=1)"
  exit "$status"
fi

start=$SECONDS
launcher=()
if command -v ccache > /dev/null; then
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$root" -B "$root/build-asan" -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g" \
  "${launcher[@]}" \
  "-DFRAMEFIELD_SANITIZE=address;undefined;float-cast-overflow" \
  -DFRAMEFIELD_BUILD_TESTS=ON -DFRAMEFIELD_BUILD_BENCH=OFF
cmake --build "$root/build-asan" -j "$jobs"
# Any report fails its test: the sanitizers exit with 86, a code no app uses; leaks too.
export ASAN_OPTIONS="exitcode=86:detect_leaks=1:strict_string_checks=1:check_initialization_order=1"
export UBSAN_OPTIONS="exitcode=86:print_stacktrace=1"
export LSAN_OPTIONS="exitcode=86"
asan_status=0
run_ctest "$root/build-asan" || asan_status=$?
echo "test.sh: sanitizer stage (build and tests) $((SECONDS - start)) s"
[ "$asan_status" -ne 0 ] && status=$asan_status
# ctest's own exit statuses decide; both summary lines are printed above.
exit "$status"
