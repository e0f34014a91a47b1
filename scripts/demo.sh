#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job: `twtlkit demo`, the paper's Case 1
# (static vs adaptive lower bounds) on the scenario compiled into the binary. Extra arguments go to
# `twtlkit demo` (e.g. --full for the paper's 20 x 2000 episodes, --out DIR, --force).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
exec "${TWTLKIT_BUILD_DIR:-$root/build}/cli/twtlkit" demo "$@"
