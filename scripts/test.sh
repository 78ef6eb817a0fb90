#!/usr/bin/env bash
# README command 2: install dependencies, build, and run every test with ctest; then the same
# suite under AddressSanitizer + UndefinedBehaviorSanitizer; then the formatting check.
# Exits non-zero on any failure.
set -uo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh || exit 1
JOBS=${LOFT_JOBS:-2}
# ccache (when installed) then shares objects between clones of the tree.
export CCACHE_BASEDIR="$(pwd)"
status=0
mkdir -p build

echo "== build (Release)"
cmake -S . -B build/test -DCMAKE_BUILD_TYPE=Release -DLOFT_BUILD_BENCHMARKS=ON >build/test.configure.log 2>&1 \
  || { cat build/test.configure.log; exit 1; }
cmake --build build/test -j"$JOBS" || exit 1
echo "== ctest (Release)"
(cd build/test && ctest --output-on-failure --no-tests=error -j"$JOBS") | tee build/test.ctest.log | tail -n 40
[[ ${PIPESTATUS[0]} -eq 0 ]] || status=1

echo "== build (ASan + UBSan)"
cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLOFT_SANITIZE=ON -DLOFT_NATIVE=OFF \
  -DLOFT_BUILD_BENCHMARKS=OFF -DLOFT_BUILD_EXAMPLES=OFF -DLOFT_HEADER_CHECK=OFF \
  -DLOFT_CONSUMER_TESTS=OFF >build/asan.configure.log 2>&1 || { cat build/asan.configure.log; exit 1; }
cmake --build build/asan -j"$JOBS" || exit 1
echo "== ctest (ASan + UBSan)"
(cd build/asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 LOFT_SANITIZER_BUILD=1 \
  ctest --output-on-failure --no-tests=error -j"$JOBS") | tee build/asan.ctest.log | tail -n 40
[[ ${PIPESTATUS[0]} -eq 0 ]] || status=1

echo "== clang-format"
CF=$(command -v clang-format-14 || command -v clang-format)
mapfile -t files < <(git ls-files '*.hpp' '*.cpp' 2>/dev/null)
if ((${#files[@]})) && ! "$CF" --dry-run --Werror "${files[@]}"; then
  echo "clang-format: files above are not formatted (run scripts/format.sh)"; status=1
fi

echo "== summary"
echo "ASan+UBSan build:"; grep -E "tests passed, " build/asan.ctest.log || echo "(no ctest summary)"
echo "Release build:"; grep -E "tests passed, " build/test.ctest.log || echo "(no ctest summary)"
exit $status
