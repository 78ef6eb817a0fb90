#!/usr/bin/env bash
# README command 1: install dependencies, build loft-vipss in Release, reconstruct a surface
# from a shipped sample of unoriented points and print where the mesh was written.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
BUILD=${LOFT_BUILD_DIR:-build/release}
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DLOFT_BUILD_TESTS=OFF -DLOFT_BUILD_BENCHMARKS=OFF \
  -DLOFT_BUILD_EXAMPLES=OFF -DLOFT_HEADER_CHECK=OFF -DLOFT_CONSUMER_TESTS=OFF >/dev/null
cmake --build "$BUILD" -j2 --target loft-vipss
SAMPLE=${1:-data/points/kitten_500.xyz}
[[ -f "$SAMPLE" ]] || SAMPLE=data/points/torus_n50.xyz
NAME=$(basename "${SAMPLE%.*}")
mkdir -p out
"$BUILD/tools/loft-vipss/loft-vipss" "$SAMPLE" -o "out/${NAME}_surface.ply" \
  --normals "out/${NAME}_normal.ply" --stats "out/${NAME}_stats.json"
echo "result: $(pwd)/out/${NAME}_surface.ply"
