#!/usr/bin/env bash
# Installs, only when missing, the Debian 12 packages twtlkit builds and tests with.
# Idempotent: a second run installs nothing and does not touch the package lists.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config ccache git
  libgtest-dev libgmock-dev libbenchmark-dev librapidcheck-dev
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev
  coinor-libipopt-dev coinor-libcbc-dev coinor-libclp-dev
  libboost-graph-dev
  nlohmann-json3-dev libyaml-cpp-dev libcli11-dev libfmt-dev
  gnuplot-nox
  clang-14 libclang-rt-14-dev
  # the fleet over DDS (fleet/): Fast DDS + its IDL compiler; Cyclone DDS (C API + idlc) for the
  # interop tests; python3 for the .msg-vs-IDL check
  libfastrtps-dev libfastcdr-dev fastddsgen cyclonedds-dev cyclonedds-tools python3
  # DDS Security key material and checks (fleet/dds/src/security.cpp; the tests' oracle is `openssl`)
  libssl-dev openssl
  # the Python module (python/) and its tests
  python3-dev pybind11-dev python3-pybind11 python3-pytest python3-numpy
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
