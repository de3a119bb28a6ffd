#!/usr/bin/env bash
# Installs what is missing, builds everything (Release) and runs the whole test suite.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh" -DFRAMEFIELD_BUILD_TESTS=ON
cd "$root/build"
ctest --output-on-failure -j "$(nproc 2>/dev/null || echo 2)" 2>&1 | tee ctest.log
# ctest's own exit status decides; its summary line is printed above.
exit "${PIPESTATUS[0]}"
