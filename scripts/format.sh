#!/usr/bin/env bash
# Formats every tracked C++ file with the committed .clang-format.
set -euo pipefail
cd "$(dirname "$0")/.."
CF=$(command -v clang-format-14 || command -v clang-format)
git ls-files '*.hpp' '*.cpp' | xargs -r "$CF" -i
