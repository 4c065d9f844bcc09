#!/usr/bin/env bash
# Installs fdslam's build and test dependencies from Debian 12's apt.
# Idempotent: packages already present are skipped; apt is only touched when something is missing.
# Usage: scripts/install_deps.sh
set -euo pipefail

required=(
  build-essential cmake pkg-config
  libeigen3-dev        # core maths
  libopencv-dev        # image I/O, imgproc, features2d (component -dev packages are incomplete)
  libtbb-dev           # parallel loops
  libcli11-dev         # command line
  libspdlog-dev libfmt-dev
  libyaml-cpp-dev      # config files
  nlohmann-json3-dev   # JSON outputs
  libnanoflann-dev     # kd-tree for reconstruction error
  libceres-dev         # bundle adjustment (backend)
  libtorch-dev         # learned place-recognition descriptors (place), CPU build of PyTorch 1.13's C++ API
  libopen3d-dev        # FPFH baseline of the relocalisation benchmark (place); the TSDF comparison bench
  libzstd-dev liblz4-dev libxxhash-dev  # saved maps: compression and checksums (map)
  libgtest-dev libgmock-dev
  libbenchmark-dev
  chromium             # the report's test opens the page in headless Chromium
)
want=("${required[@]}")

missing=()
for pkg in "${want[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

# npm packages of web/ (three.js), at the versions web/package-lock.json pins.
install_web() {
  local web
  web="$(cd "$(dirname "$0")/.." && pwd)/web"
  if [[ -f "$web/node_modules/three/package.json" ]] &&
     grep -q "\"version\": \"$(grep -A2 '"node_modules/three"' "$web/package-lock.json" | sed -n 's/.*"version": "\(.*\)".*/\1/p')\"" \
       "$web/node_modules/three/package.json"; then
    echo "install_deps: web/node_modules up to date"
    return
  fi
  echo "install_deps: npm ci in web/"
  (cd "$web" && npm ci --no-audit --no-fund)
}

# npm installs three.js for report.html (web/package.json), bundled into the page at build time. It comes
# with a nodejs package (nodesource's) or as Debian's npm package: only a missing command is installed.
command -v npm > /dev/null || missing+=(npm)

if ((${#missing[@]} == 0)); then
  echo "install_deps: all ${#want[@]} packages present"
  install_web
  exit 0
fi

echo "install_deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
install_web
echo "install_deps: done"
