#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine (run as root from the repository root):
#   bash scripts/setup.sh run    install missing packages, build, run the main job
#   bash scripts/setup.sh test   install missing packages, build, run the whole test suite, the
#                                package check (scripts/check_package.sh) and the fuzz smoke run
#                                (scripts/fuzz.sh: every parser's libFuzzer harness a few seconds)
#   bash scripts/setup.sh build  install missing packages and build only
# Environment: BUILD_DIR (default build), JOBS (default: number of cores), CI (warnings are
# errors when set).
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:-run}"
build_dir="${BUILD_DIR:-build}"
jobs="${JOBS:-$(nproc)}"

install_packages() {
  mapfile -t wanted < <(grep -v -E '^\s*(#|$)' scripts/packages.txt)
  local missing=()
  for pkg in "${wanted[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$pkg")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "setup: all ${#wanted[@]} packages present"
    return
  fi
  echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# Node.js and npm for the viewer's script (viewer/web, docs/viewer.md): the machine's own when it
# has both, else Debian's.
install_node() {
  if command -v node >/dev/null && command -v npm >/dev/null; then
    return
  fi
  echo "setup: installing nodejs and npm"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends nodejs npm
}

# The viewer's npm packages (three.js, esbuild), exactly as viewer/web/package-lock.json pins
# them; again only when the lock file changed since the last install. No install scripts run:
# esbuild's JS API finds its platform binary package by itself.
install_web() {
  local web=viewer/web
  if [ -f "$web/node_modules/.dvr-installed-lock" ] && cmp -s "$web/package-lock.json" "$web/node_modules/.dvr-installed-lock"; then
    echo "setup: viewer npm packages present"
    return
  fi
  echo "setup: installing the viewer's npm packages (npm ci in $web)"
  (cd "$web" && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error)
  cp "$web/package-lock.json" "$web/node_modules/.dvr-installed-lock"
}

build() {
  local werror=OFF
  [ -n "${CI:-}" ] && werror=ON
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDVR_WERROR="$werror" >/dev/null
  cmake --build "$build_dir" -j "$jobs"
}

case "$mode" in
  build)
    install_packages
    install_node
    install_web
    build
    ;;
  run)
    install_packages
    install_node
    install_web
    build
    # The main job: the learned planner (guided search with the shipped network,
    # models/pick_place.dvrm) on the shipped handover scene with an occupied goal (b2 must make
    # room, and b1 goes from the left hand to the right), then a picture of the plan and the 3-D
    # viewer page (open plan.html in a browser; docs/viewer.md).
    "$build_dir/dvr" plan domains/pick_place/scenes/handover_occupied.yaml --strategy guided \
        --render plan.png --json plan.json --view plan.html
    ;;
  test)
    install_packages
    install_node
    install_web
    build
    ctest --test-dir "$build_dir" --output-on-failure -j "$jobs"
    # dvr as a CMake package: install into a temporary prefix, build and run examples/extension
    # against it (docs/extending.md, "Using dvr from another project").
    JOBS="$jobs" bash scripts/check_package.sh "$build_dir"
    # Every parser's libFuzzer harness a few seconds on its seed corpus, in a clang build of its
    # own (build-fuzz/; docs/fuzzing.md). Fails on any crash, hang or sanitizer report.
    JOBS="$jobs" bash scripts/fuzz.sh build
    bash scripts/fuzz.sh smoke
    ;;
  *)
    echo "usage: bash scripts/setup.sh run|test|build" >&2
    exit 2
    ;;
esac
