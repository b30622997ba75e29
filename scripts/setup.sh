#!/usr/bin/env bash
# Installs neckdyn's build and test dependencies (Debian 12 packages) if any is missing.
# Idempotent: when everything is present it does nothing (no apt-get update, no network).
# See docs/dependencies.md for why each package is needed.
set -euo pipefail

PACKAGES=(
  g++
  cmake
  ninja-build
  libeigen3-dev
  libcli11-dev
  libfmt-dev
  nlohmann-json3-dev
  libgtest-dev
  libbenchmark-dev
  python3-venv      # scripts/oracle_venv.sh, scripts/d3plot_venv.sh: venvs of the oracle tests
  chromium          # tests/browser: report.html opened in headless Chromium (label browser)
  fonts-dejavu-core # the fonts Chromium renders the report with
  clang-14          # scripts/build_sanitize.sh: the deck fuzzer (libFuzzer), build-fuzz/
  libclang-rt-14-dev  # clang's runtimes: libFuzzer, AddressSanitizer, UndefinedBehaviorSanitizer
  libomp-14-dev     # OpenMP for clang (the fuzz build links the project's OpenMP targets)
  libassimp-dev     # geometry: surface import (STL, OBJ, PLY, OFF, glTF) and run export (GLB, PLY)
  libcgal-dev       # geometry: AABB trees (inside tests, distances, ray casts) of the muscle mesher
  libmeshoptimizer-dev  # geometry: decimation of bone surfaces to rigid shells
  libsuitesparse-dev    # implicit: CHOLMOD sparse Cholesky of the static preload solve
)

missing=()
for p in "${PACKAGES[@]}"; do
  # dpkg -s also knows removed-but-configured packages: require the installed state.
  if ! dpkg -s "$p" 2>/dev/null | grep -q '^Status: install ok installed'; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=()
if [[ $(id -u) -ne 0 ]]; then
  SUDO=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
"${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive \
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
