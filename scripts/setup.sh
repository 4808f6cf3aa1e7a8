#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs the Debian packages magex needs to build, test and benchmark. Idempotent: installs
# only what is missing, and runs apt-get update only when something is. Needs root (or sudo).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libcli11-dev nlohmann-json3-dev libyaml-cpp-dev
  libpng-dev libcairo2-dev libgif-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin
  clang-format-14
  # the Python module (docs/python.md) and its PyTorch example
  pybind11-dev python3-dev python3-numpy python3-torch
  # headless browser for the viewer page's test (tests/cli/view_browser_test.cpp skips without it)
  chromium
)
if [[ "${MAGEX_SETUP_EXTRA:-}" != "" ]]; then
  read -r -a extra <<<"${MAGEX_SETUP_EXTRA}"
  packages+=("${extra[@]}")
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo=""
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null; then sudo="sudo"; else
    echo "setup: error: missing packages (${missing[*]}) and not root; run as root or install them" >&2
    exit 1
  fi
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
