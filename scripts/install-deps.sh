#!/usr/bin/env bash
# Installs the Debian 12 packages loft's build, tests, tools and benchmarks use.
# Skips apt entirely when every package is already installed. Extra packages may be given as
# arguments (scripts/fuzz.sh adds clang-14 and libfuzzer-14-dev, which CI does not need).
set -euo pipefail
PKGS=(build-essential cmake ccache clang-format libeigen3-dev catch2 libbenchmark-dev
      libspectra-dev liblbfgspp-dev libnlopt-cxx-dev libopenmesh-dev libcgal-dev
      libnanoflann-dev nlohmann-json3-dev libcli11-dev libopenblas-dev liblapacke-dev libtet1.5-dev
      doxygen libjs-mathjax)
PKGS+=("$@")
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "loft: installing ${missing[*]}" >&2
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi
