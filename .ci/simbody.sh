#!/usr/bin/env bash
# Builds Simbody 3.7 in Release from Debian's own source package, once, into a
# machine-level cache outside the checkout, and prints the prefix.
#
# Why: Debian's libsimbody is built without NDEBUG (its debug checks on, about
# 17 % of the time in dynamic_cast), and runs hoptune's simulations 2-2.7x
# slower than a Release build of the same source, with identical step counts.
#
# The cache key is the source package version and a hash of this script's
# build settings, so a new Debian version or a change of flags builds anew and
# anything else reuses the cache: a second run builds nothing. The build goes
# to a temporary folder and is renamed into place only when it is complete, so
# an interrupted build never leaves a half-installed prefix behind.
#
# Environment:
#   HOPTUNE_CACHE   cache root (default /var/cache/hoptune, or
#                   $XDG_CACHE_HOME/hoptune when /var/cache is not writable)
#   HOPTUNE_JOBS    parallel compile jobs (default: nproc)
# Output: the install prefix on the last line of stdout; progress on stderr.
set -euo pipefail

say() { printf 'simbody: %s\n' "$*" >&2; }

if [ -n "${HOPTUNE_CACHE:-}" ]; then
  CACHE="$HOPTUNE_CACHE"
elif mkdir -p /var/cache/hoptune 2>/dev/null && [ -w /var/cache/hoptune ]; then
  CACHE=/var/cache/hoptune
else
  CACHE="${XDG_CACHE_HOME:-$HOME/.cache}/hoptune"
fi
JOBS="${HOPTUNE_JOBS:-$(nproc)}"

# The version Debian would give us, from the installed -dev package (deps.sh
# installs it first, so the headers of both builds are the same release).
VERSION=$(dpkg-query -W -f='${Version}' libsimbody-dev 2>/dev/null || true)
if [ -z "$VERSION" ]; then
  say "libsimbody-dev is not installed; run .ci/deps.sh first"
  exit 1
fi

# Everything that changes the binaries goes into the key.
BUILD_TYPE=Release
CMAKE_ARGS=(
  -DCMAKE_BUILD_TYPE="$BUILD_TYPE"
  -DBUILD_EXAMPLES=OFF -DBUILD_VISUALIZER=OFF -DBUILD_TESTING=OFF
  -DBUILD_STATIC_LIBRARIES=OFF -DBUILD_DYNAMIC_LIBRARIES=ON
  -DINSTALL_DOCS=OFF
)
KEY=$(printf '%s\n' "$VERSION" "${CMAKE_ARGS[@]}" "$(gcc -dumpfullversion)" | sha256sum | cut -c1-12)
PREFIX="$CACHE/simbody-${VERSION//[^A-Za-z0-9.+-]/_}-$KEY"

if [ -f "$PREFIX/lib/cmake/simbody/SimbodyConfig.cmake" ] && [ -f "$PREFIX/hoptune-build.txt" ]; then
  say "cached Release build $PREFIX"
  echo "$PREFIX"
  exit 0
fi

mkdir -p "$CACHE"
WORK=$(mktemp -d "$CACHE/.build-XXXXXX")
trap 'rm -rf "$WORK"' EXIT
STAGE="$WORK/prefix"

say "building Simbody $VERSION ($BUILD_TYPE) into $PREFIX; about 7 min on 2 cores"
say "fetching Debian's source package (apt-get source simbody=$VERSION)"
# apt-get source needs a deb-src entry for the archive already in use.
if ! apt-get source --print-uris "simbody=$VERSION" >/dev/null 2>&1; then
  say "no deb-src entry for simbody; deps.sh adds one (/etc/apt/sources.list.d/hoptune-src.sources)"
  exit 1
fi
(cd "$WORK" && apt-get source -qq "simbody=$VERSION" >/dev/null 2>&1) || {
  say "apt-get source simbody=$VERSION failed"
  exit 1
}
SRC=$(find "$WORK" -maxdepth 1 -type d -name 'simbody-*' | head -n 1)
[ -n "$SRC" ] || { say "source folder not found after apt-get source"; exit 1; }

# Debian's patches drop the default of SIMBODY_VISUALIZER_INSTALL_DIR, so it
# must be passed even with the visualizer off (shared notes, 2026-12-17).
cmake -S "$SRC" -B "$WORK/build" "${CMAKE_ARGS[@]}" \
  -DCMAKE_INSTALL_PREFIX="$PREFIX" \
  -DSIMBODY_VISUALIZER_INSTALL_DIR="$PREFIX/libexec" >"$WORK/configure.log" 2>&1 || {
  tail -n 30 "$WORK/configure.log" >&2
  exit 1
}
cmake --build "$WORK/build" -j"$JOBS" >"$WORK/build.log" 2>&1 || {
  tail -n 40 "$WORK/build.log" >&2
  exit 1
}
# Install into a staging copy of the final prefix (DESTDIR), then move the
# finished tree into place in one rename.
DESTDIR="$WORK/stage" cmake --install "$WORK/build" >"$WORK/install.log" 2>&1 || {
  tail -n 20 "$WORK/install.log" >&2
  exit 1
}
mv "$WORK/stage$PREFIX" "$STAGE"
{
  echo "Simbody $VERSION, CMAKE_BUILD_TYPE=$BUILD_TYPE (NDEBUG defined), built by hoptune .ci/simbody.sh"
  echo "key $KEY: ${CMAKE_ARGS[*]} gcc $(gcc -dumpfullversion)"
  date -u +"built %Y-%m-%dT%H:%M:%SZ"
} >"$STAGE/hoptune-build.txt"
rm -rf "$PREFIX"
mv "$STAGE" "$PREFIX"
say "done: $PREFIX"
echo "$PREFIX"
