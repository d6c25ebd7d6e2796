#!/usr/bin/env bash
# Install the Debian packages ccflutter needs, only those that are missing.
# Runs apt-get update only when a package cannot be found. As root, or through sudo.
set -euo pipefail

packages=(
  build-essential cmake git pkg-config libssl-dev
  libeigen3-dev libyaml-cpp-dev libsuitesparse-dev libhdf5-dev hdf5-tools
  libcli11-dev catch2 libtbb-dev libspectra-dev libfmt-dev nlohmann-json3-dev
  libopenmpi-dev openmpi-bin libbenchmark-dev
  python3-h5py python3-numpy python3-matplotlib python3-pandas
)
# The hardening stages of .ci/run (scripts/ci_hardening.sh): clang and its runtimes for libFuzzer,
# llvm for llvm-symbolizer (readable sanitizer stacks).
packages+=(clang libclang-rt-14-dev llvm)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [ "$status" = "install ok installed" ] || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then sudo="sudo"; else
    echo "deps: missing packages ${missing[*]}; run as root or install sudo" >&2
    exit 1
  fi
fi
echo "deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
if ! $sudo apt-get install -y --no-install-recommends "${missing[@]}"; then
  $sudo apt-get update
  $sudo apt-get install -y --no-install-recommends "${missing[@]}"
fi
