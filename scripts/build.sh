#!/usr/bin/env bash
# Configures and builds twtlkit into build/ (Release, ccache when present).
# CI=true turns warnings into errors.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${TWTLKIT_BUILD_DIR:-$root/build}
werror=OFF
if [ "${CI:-}" = "true" ]; then werror=ON; fi
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DTWTLKIT_WERROR=$werror "${launcher[@]}" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
