#!/usr/bin/env bash
# Install the Debian packages ccflutter needs, only those that are missing, then the npm packages
# of the study explorer (package.json, pinned in package-lock.json) with `npm ci`, only when
# node_modules/ is missing or was installed from another lock file.
# Runs apt-get update only when a package cannot be found. As root, or through sudo.
set -euo pipefail
cd "$(dirname "$0")/.."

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
# The explorer's browser tests (tests/browser/): headless Chromium, driven by playwright-core.
packages+=(chromium)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [ "$status" = "install ok installed" ] || missing+=("$p")
done
install_debian_packages() {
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
}
[ ${#missing[@]} -eq 0 ] || install_debian_packages

# npm packages: uPlot (inlined into the explorer pages) and playwright-core (the browser tests).
# Node.js >= 20 comes with the machine (playwright-core needs it).
if ! command -v npm >/dev/null 2>&1 || ! node -e 'process.exit(parseInt(process.versions.node) < 20 ? 1 : 0)'; then
  echo "deps: the explorer needs Node.js >= 20 with npm on PATH (found: $(node --version 2>/dev/null || echo none))" >&2
  exit 1
fi
stamp=node_modules/.ccflutter-lock.sha256
want=$(sha256sum package-lock.json | cut -d' ' -f1)
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
  echo "deps: npm ci (package-lock.json)" >&2
  npm ci --no-audit --no-fund --loglevel=error
  echo "$want" > "$stamp"
fi
