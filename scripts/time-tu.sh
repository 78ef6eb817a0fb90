#!/usr/bin/env bash
# Compiler launcher that measures every translation unit: appends
#   <CPU s (user+sys)> <wall s> <peak RSS MB> <object>
# to $LOFT_TU_LOG (default build/tu-times.log). Use it to see where build time goes:
#   CCACHE_DISABLE=1 LOFT_TU_LOG=$PWD/build/tu.log cmake -S . -B build/t \
#     -DCMAKE_CXX_COMPILER_LAUNCHER=$PWD/scripts/time-tu.sh && cmake --build build/t -j2
#   sort -rn build/tu.log | head
# CPU time is the figure to compare: wall time depends on what else the machine runs.
out="" prev=""
for a in "$@"; do
  [[ $prev == -o ]] && out=$a
  prev=$a
done
tf=$(mktemp)
/usr/bin/time -o "$tf" -f '%U %S %e %M' "$@"
rc=$?
# (a failing command adds a "Command exited with non-zero status" line before the figures)
read -r u s e m < <(tail -n 1 "$tf")
rm -f "$tf"
printf '%.1f %.1f %d %s\n' "$(echo "$u + $s" | bc)" "$e" "$((m / 1024))" "$out" \
  >>"${LOFT_TU_LOG:-build/tu-times.log}"
exit $rc
