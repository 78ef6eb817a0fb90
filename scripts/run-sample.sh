#!/usr/bin/env bash
# README command 1: install dependencies, build in Release, run loft's main job on a shipped
# sample and print where the result was written.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
BUILD=${LOFT_BUILD_DIR:-build/release}
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DLOFT_BUILD_TESTS=OFF -DLOFT_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$BUILD" -j2 --target loft-core-demo
mkdir -p out
"$BUILD/examples/loft-core-demo" out/core_demo.obj
echo "result: $(pwd)/out/core_demo.obj"
