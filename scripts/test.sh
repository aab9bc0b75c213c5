#!/usr/bin/env bash
# Builds and runs all tests. With --sanitize: the same under AddressSanitizer and UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-tests
config=(-DCMAKE_BUILD_TYPE=Release -DMOTION_PYTHON=ON -DMOTION_MPI=ON)
if [ "${1:-}" = "--sanitize" ]; then
    # Without the Python module (an interpreter would need the sanitizers' runtime preloaded) and
    # without MPI (OpenMPI's own allocations alarm LeakSanitizer); the split search still runs
    # sanitized, over ranks simulated by threads (tests/process_group_test.cpp).
    build=build-sanitize
    config=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DMOTION_SANITIZE=ON -DMOTION_PYTHON=OFF -DMOTION_MPI=OFF)
    export LSAN_OPTIONS="suppressions=$(pwd)/tests/sanitizer/lsan.supp:print_suppressions=0"
fi
cmake -S . -B "$build" "${config[@]}" -DMOTION_BUILD_TESTS=ON >/dev/null
cmake --build "$build" -j "$(nproc)"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)"
