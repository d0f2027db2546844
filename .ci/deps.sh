#!/usr/bin/env bash
# Installs the Debian packages hoptune needs, only those that are missing.
# Idempotent: with everything present it only asks dpkg and returns.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libsimbody-dev libnlopt-cxx-dev coinor-libipopt-dev libeigen3-dev libpagmo-dev
  libomp-dev libgtest-dev libbenchmark-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  gnuplot-nox
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#PACKAGES[@]} Debian packages present"
  exit 0
fi

echo "deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
