#!/usr/bin/env bash
# Installs the Debian packages hoptune needs, only those that are missing.
# Idempotent: with everything present it only asks dpkg and returns.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config dpkg-dev ccache
  libsimbody-dev libnlopt-cxx-dev coinor-libipopt-dev libeigen3-dev libpagmo-dev
  libomp-dev libgtest-dev libbenchmark-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  python3-dev pybind11-dev python3-numpy python3-pytest
  gnuplot-nox
  openmpi-bin libopenmpi-dev
  chromium
)
# `.ci/deps.sh --fuzz` also installs what tools/fuzz.sh needs: Debian's clang
# and its libFuzzer runtime.
if [ "${1:-}" = "--fuzz" ]; then PACKAGES+=(clang libclang-rt-14-dev); fi

# Simbody is built in Release from Debian's own source package (.ci/simbody.sh),
# which needs a deb-src entry for the archive the machine already uses.
SRC_LIST=/etc/apt/sources.list.d/hoptune-src.sources
need_update=0
if ! grep -rqsE '^(Types:.*deb-src|deb-src )' /etc/apt/sources.list /etc/apt/sources.list.d/; then
  echo "deps: adding a deb-src entry ($SRC_LIST) for apt-get source simbody"
  SUDO_TEE="tee"; if [ "$(id -u)" -ne 0 ]; then SUDO_TEE="sudo tee"; fi
  # The same archives as the binary entries, as deb-src (deb822 or one-line).
  if [ -f /etc/apt/sources.list.d/debian.sources ]; then
    sed -E 's/^Types:[[:space:]]*deb[[:space:]]*$/Types: deb-src/' \
      /etc/apt/sources.list.d/debian.sources | $SUDO_TEE "$SRC_LIST" >/dev/null
  elif [ -f /etc/apt/sources.list ] && grep -qE '^deb ' /etc/apt/sources.list; then
    SRC_LIST=/etc/apt/sources.list.d/hoptune-src.list
    sed -nE 's/^deb (.*)$/deb-src \1/p' /etc/apt/sources.list | $SUDO_TEE "$SRC_LIST" >/dev/null
  else
    echo "deps: no Debian archive entry found to mirror as deb-src" >&2
    exit 1
  fi
  need_update=1
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#PACKAGES[@]} Debian packages present"
  if [ "$need_update" = 1 ]; then $SUDO apt-get update -qq; fi
  exit 0
fi

echo "deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
