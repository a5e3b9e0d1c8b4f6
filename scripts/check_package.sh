#!/usr/bin/env bash
# Checks dvr as a CMake package (docs/extending.md, "Using dvr from another project"):
#   1. builds the dvr target in BUILD_DIR (configuring it first when it has no CMakeCache.txt),
#      which builds every library, the dvr binary and the torch plugin, i.e. all that is installed;
#   2. `cmake --install` into a fresh temporary prefix, and checks that the package files there
#      name neither the source nor the build tree;
#   3. configures and builds examples/extension against that prefix alone (CMAKE_PREFIX_PATH);
#   4. runs the example (its own checks decide the exit code) and the installed dvr binary.
# Usage: bash scripts/check_package.sh [BUILD_DIR]   (default: $BUILD_DIR, else build)
# Environment: JOBS (default: number of cores), CI (warnings are errors in the example when set),
# KEEP=1 keeps the temporary folder (printed) for inspection.
set -euo pipefail
cd "$(dirname "$0")/.."
source_dir="$(pwd)"
build_dir="${1:-${BUILD_DIR:-build}}"
jobs="${JOBS:-$(nproc)}"

if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
fi
cmake --build "$build_dir" -j "$jobs" --target dvr
build_dir="$(cd "$build_dir" && pwd)"

work="$(mktemp -d "${TMPDIR:-/tmp}/dvr-package.XXXXXX")"
if [ -n "${KEEP:-}" ]; then
  echo "check_package: keeping $work"
else
  trap 'rm -rf "$work"' EXIT
fi
prefix="$work/prefix"

echo "check_package: installing into $prefix"
cmake --install "$build_dir" --prefix "$prefix" --strip >"$work/install.log"
test -f "$prefix/lib/cmake/dvr/dvrConfig.cmake"
test -f "$prefix/include/dvr/solvers/solver.h"
test -x "$prefix/bin/dvr"
if grep -rl -e "$source_dir" -e "$build_dir" "$prefix/lib/cmake/dvr"; then
  echo "check_package: the installed package files above refer to the source or build tree" >&2
  exit 1
fi

flags=()
[ -n "${CI:-}" ] && flags+=("-DCMAKE_CXX_FLAGS=-Werror")
if command -v ccache >/dev/null; then flags+=("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"); fi
echo "check_package: building examples/extension against the installed package"
cmake -S examples/extension -B "$work/extension" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_PREFIX_PATH="$prefix" "${flags[@]}" >"$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/extension" -j "$jobs"

echo "check_package: running the example"
"$work/extension/dvr_extension"
(cd "$work" && "$prefix/bin/dvr" solvers list >/dev/null)
echo "check_package: ok"
