#!/usr/bin/env bash
# README command 2: install dependencies, build, and run every test with ctest; then the same
# suite under AddressSanitizer + UndefinedBehaviorSanitizer; then the formatting check.
# Prints the wall time of every stage and the total (docs/development.md has the budget).
# Exits non-zero on any failure.
set -uo pipefail
cd "$(dirname "$0")/.."
JOBS=${LOFT_JOBS:-2}
# ccache (when installed) then shares objects between clones of the tree; CCACHE_DISABLE=1 for a
# cold measurement.
export CCACHE_BASEDIR="$(pwd)"
status=0
mkdir -p build
T_START=$(date +%s)
TIMES=()

# stage <name> <command...>: runs the command, records its wall time under <name>.
stage() {
  local name=$1 t0 rc
  shift
  t0=$(date +%s)
  "$@"
  rc=$?
  TIMES+=("$(printf '%-26s %5d s' "$name" $(($(date +%s) - t0)))")
  return $rc
}
report_times() {
  echo "== stage times (wall)"
  printf '  %s\n' "${TIMES[@]}"
  printf '  %-26s %5d s\n' "total" $(($(date +%s) - T_START))
}
configure() { # configure <dir> <log> <cmake args...>
  local dir=$1 log=$2
  shift 2
  cmake -S . -B "$dir" "$@" >"$log" 2>&1 || { cat "$log"; return 1; }
}
run_ctest() { # run_ctest <dir> <log> "<ctest args>" [env...]
  local dir=$1 log=$2 args=$3
  shift 3
  # One BLAS thread per test process (tool tests too): ctest already runs -j"$JOBS" in parallel.
  # shellcheck disable=SC2086 # $args is a list of ctest options
  (cd "$dir" && env OPENBLAS_NUM_THREADS=1 "$@" ctest --output-on-failure --no-tests=error -j"$JOBS" $args) | tee "$log" | tail -n 40
  return "${PIPESTATUS[0]}"
}

stage "install dependencies" bash scripts/install-deps.sh || exit 1

echo "== build (Release)"
stage "configure (Release)" configure build/test build/test.configure.log \
  -DCMAKE_BUILD_TYPE=Release -DLOFT_BUILD_BENCHMARKS=ON -DLOFT_WITH_TETGEN=ON || { report_times; exit 1; }
stage "build (Release)" cmake --build build/test -j"$JOBS" || { report_times; exit 1; }
echo "== ctest (Release)"
stage "ctest (Release)" run_ctest build/test build/test.ctest.log "" || status=1

# The sanitizer build: -O1 -g1 (file and line in every report; full -O2 -g cost three times the
# Release build, docs/development.md), NDEBUG as in Release so both builds test the same code.
# Without the optional CGAL adapter (GPL-3): loft's own code is what the sanitizers check, and the
# repair is tested with its default native triangulator as a user without CGAL builds it; the
# CGAL cross-check runs in the Release build.
echo "== build (ASan + UBSan)"
stage "configure (ASan+UBSan)" configure build/asan build/asan.configure.log \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
  -DLOFT_SANITIZE=ON -DLOFT_NATIVE=OFF -DLOFT_WITH_CGAL=OFF -DLOFT_BUILD_BENCHMARKS=OFF -DLOFT_BUILD_EXAMPLES=OFF \
  -DLOFT_HEADER_CHECK=OFF -DLOFT_CONSUMER_TESTS=OFF || { report_times; exit 1; }
stage "build (ASan+UBSan)" cmake --build build/asan -j"$JOBS" || { report_times; exit 1; }
echo "== ctest (ASan + UBSan)"
# The test cases tagged [.slow] (ctest label `slow`: larger instances of checks that also run at a
# small size, shipped-data runs) run in the Release build only.
stage "ctest (ASan+UBSan)" run_ctest build/asan build/asan.ctest.log "-LE slow" ASAN_OPTIONS=detect_leaks=1 \
  UBSAN_OPTIONS=print_stacktrace=1 || status=1

echo "== clang-format"
format_check() {
  local CF files
  CF=$(command -v clang-format-14 || command -v clang-format)
  mapfile -t files < <(git ls-files '*.hpp' '*.cpp' 2>/dev/null)
  if ((${#files[@]})) && ! "$CF" --dry-run --Werror "${files[@]}"; then
    echo "clang-format: files above are not formatted (run scripts/format.sh)"
    return 1
  fi
}
stage "clang-format" format_check || status=1

echo "== summary"
echo "ASan+UBSan build:"; grep -E "tests passed, " build/asan.ctest.log || echo "(no ctest summary)"
echo "Release build:"; grep -E "tests passed, " build/test.ctest.log || echo "(no ctest summary)"
report_times
exit $status
