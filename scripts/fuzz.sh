#!/usr/bin/env bash
# Runs every libFuzzer target of fuzz/ for SECONDS each (default 60), with a 5 s limit per input
# and a 2 GB memory limit, leak detection on. Fails on any crash, sanitizer report, leak, timeout
# or out-of-memory; the offending inputs are in $BUILD/artifacts/<target>/. Not part of CI.
#   scripts/fuzz.sh [SECONDS]
# Environment: LOFT_FUZZ_BUILD (build dir, default build/fuzz), LOFT_FUZZ_CXX (default
# clang++-14), LOFT_FUZZ_TARGETS (default: all), LOFT_FUZZ_JOBS (build jobs, default 2),
# LOFT_FUZZ_TIMEOUT (seconds per input, default 5; libFuzzer measures wall time, so on a loaded
# machine raise it and replay the inputs the log reports as slow, which must take < 5 s alone).
# The corpus grows in $BUILD/corpus/<target> (seeded from fuzz/corpus/<target>); a summary line
# per target (executions, coverage) goes to $BUILD/fuzz-summary.txt.
set -euo pipefail
SECONDS_PER_TARGET=${1:-60}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${LOFT_FUZZ_BUILD:-$ROOT/build/fuzz}
CXX=${LOFT_FUZZ_CXX:-clang++-14}
TARGETS=${LOFT_FUZZ_TARGETS:-"contour xyz ply obj protocol candidates tool_vipss tool_sections tool_repair"}
JOBS=${LOFT_FUZZ_JOBS:-2}
TIMEOUT=${LOFT_FUZZ_TIMEOUT:-5}

bash "$ROOT/scripts/install-deps.sh" clang-14 libfuzzer-14-dev
cmake -S "$ROOT/fuzz" -B "$BUILD" -DCMAKE_CXX_COMPILER="$CXX" >/dev/null
# only the targets asked for (a tool target is missing when its dependencies are)
available=$(cmake --build "$BUILD" --target help | grep -o 'fuzz_[a-z_]*' | sort -u)
build_targets=()
for t in $TARGETS; do grep -qx "fuzz_$t" <<<"$available" && build_targets+=("fuzz_$t"); done
((${#build_targets[@]})) && cmake --build "$BUILD" -j"$JOBS" --target "${build_targets[@]}" >/dev/null

declare -A DICT=([ply]=ply.dict [obj]=obj.dict [candidates]=candidates.dict [xyz]=numbers.dict
  [contour]=numbers.dict [protocol]=numbers.dict [tool_vipss]=numbers.dict
  [tool_sections]=numbers.dict [tool_repair]=numbers.dict)
# the tool targets run a whole tool per input: small inputs keep each run far below the 5 s limit
declare -A MAXLEN=([tool_vipss]=600 [tool_sections]=600 [tool_repair]=600)
# a RAM file system for the per-input temporary files (7x the executions of /tmp here)
TMPDIR_FUZZ=$(mktemp -d -p /dev/shm 2>/dev/null || mktemp -d)
trap 'rm -rf "$TMPDIR_FUZZ"' EXIT
: >"$BUILD/fuzz-summary.txt"
failed=0
for t in $TARGETS; do
  corpus=$BUILD/corpus/$t
  art=$BUILD/artifacts/$t
  mkdir -p "$corpus" "$art"
  cp -n "$ROOT/fuzz/corpus/$t/"* "$corpus/" 2>/dev/null || true
  args=(-max_total_time="$SECONDS_PER_TARGET" -timeout="$TIMEOUT" -report_slow_units=5
    -rss_limit_mb=2048 -malloc_limit_mb=2048
    -detect_leaks=1 -print_final_stats=1 -artifact_prefix="$art/")
  [[ -n ${DICT[$t]:-} ]] && args+=(-dict="$ROOT/fuzz/dict/${DICT[$t]}")
  [[ -n ${MAXLEN[$t]:-} ]] && args+=(-max_len="${MAXLEN[$t]}")
  if [[ ! -x $BUILD/fuzz_$t ]]; then  # a tool target whose dependencies are missing
    echo "fuzz_$t: not built (see fuzz/CMakeLists.txt), skipped" | tee -a "$BUILD/fuzz-summary.txt"
    continue
  fi
  log=$BUILD/fuzz_$t.log
  echo "fuzz_$t: ${SECONDS_PER_TARGET}s ..."
  if LOFT_FUZZ_TMP=$TMPDIR_FUZZ "$BUILD/fuzz_$t" "${args[@]}" "$corpus" >"$log" 2>&1; then
    status=ok
  else
    status=FAILED
    failed=1
  fi
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
  cov=$(grep -E '^#[0-9]+' "$log" | tail -1 | grep -o 'cov: [0-9]*' | grep -o '[0-9]*' || echo '?')
  ft=$(grep -E '^#[0-9]+' "$log" | tail -1 | grep -o 'ft: [0-9]*' | grep -o '[0-9]*' || echo '?')
  line="fuzz_$t $status execs=$execs cov=$cov ft=$ft corpus=$(ls "$corpus" | wc -l)"
  echo "$line" | tee -a "$BUILD/fuzz-summary.txt"
  if [[ $status != ok ]]; then
    grep -E 'SUMMARY|ERROR|Test unit written|uncaught|terminate|contract broken' "$log" | head -5 || true
    ls "$art" | head -5
  fi
done
exit $failed
