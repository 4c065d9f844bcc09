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
)
want=("${required[@]}")

missing=()
for pkg in "${want[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install_deps: all ${#want[@]} packages present"
  exit 0
fi

echo "install_deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install_deps: done"
