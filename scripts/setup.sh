#!/usr/bin/env bash
# Installs every Debian package voxscene needs, then configures and builds it in
# build/ (Release, ccache, Ninja). Idempotent: a second run only rebuilds what changed.
# clang-14, its sanitizer runtimes and llvm-14 (llvm-symbolizer, for readable reports)
# are for the reader fuzzers, scripts/fuzz.sh.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake pkg-config ninja-build ccache git python3
  libtorch-dev libopenblas0-openmp libgloo-dev
  libopenvdb-dev libopenvdb-tools libtbb-dev libblosc-dev libboost-iostreams-dev
  libembree-dev libtinygltf-dev libstb-dev libtinyobjloader-dev
  libglm-dev libflann-dev liblz4-dev
  libopenimageio-dev openimageio-tools libopencv-core-dev
  nlohmann-json3-dev catch2 libcli11-dev libspdlog-dev libzip-dev libssl-dev
  sweethome3d-furniture
  libmujoco-dev libmujoco-samples
  chromium
  clang-14 libclang-rt-14-dev llvm-14
)

# npm (for the report's three.js) only where there is none: a node from elsewhere
# (NodeSource) brings its own npm and conflicts with Debian's.
command -v npm >/dev/null || PACKAGES+=(npm)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
  SUDO=""
  [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# libtorch's small 3D convolutions go through BLAS: make sure it is OpenBLAS.
blas=$(readlink -f /usr/lib/"$(gcc -dumpmachine)"/libblas.so.3 || true)
[[ $blas == *openblas* ]] || echo "setup: warning: libblas.so.3 is $blas, not OpenBLAS (3D convolutions will be slow)"

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
# VOXSCENE_FAIL_ON_WARNINGS=1 (CI): any compiler warning fails the build. Read from the
# build log rather than with -Werror, so that objects ccache replays (with their
# warnings) count too and CI shares the cache of an ordinary build.
if [[ ${VOXSCENE_FAIL_ON_WARNINGS:-0} == 1 ]]; then
  ninja -C build -j"${VOXSCENE_JOBS:-2}" 2>&1 | tee build/build.log
  [[ ${PIPESTATUS[0]} -eq 0 ]] || exit 1
  if grep -q "warning:" build/build.log; then
    echo "setup: the build has compiler warnings (above); CI refuses them" >&2
    exit 1
  fi
else
  ninja -C build -j"${VOXSCENE_JOBS:-2}"
fi
echo "setup: built build/voxscene"

# The viewer of `voxscene report`: npm's three 0.147 (the last release with classic
# scripts, which load from file:// pages) into data/web/three.
web=data/web/three
if [[ ! -f $web/OrbitControls.js ]]; then
  tmp=$(mktemp -d)
  if (cd "$tmp" && npm install --silent --no-audit --no-fund three@0.147.0 >npm.log 2>&1); then
    mkdir -p "$web"
    cp "$tmp/node_modules/three/build/three.min.js" "$tmp/node_modules/three/examples/js/loaders/GLTFLoader.js" \
       "$tmp/node_modules/three/examples/js/controls/OrbitControls.js" "$tmp/node_modules/three/LICENSE" "$web/"
    echo "setup: three.js 0.147.0 in $web (for voxscene report)"
  else
    echo "setup: warning: npm install three failed ($tmp/npm.log): voxscene report will not run"
  fi
  rm -rf "$tmp"
fi
