#!/usr/bin/env bash
# Installs every dependency of rgbdlab from Debian's archive. Non-interactive and idempotent.
set -euo pipefail
packages=(
  build-essential cmake ninja-build ccache pkg-config clang-format clang libclang-rt-dev
  libeigen3-dev libpcl-dev libopencv-dev libembree-dev libtbb-dev
  libbullet-dev libbullet-extras-dev libyaml-cpp-dev nlohmann-json3-dev libceres-dev liboctomap-dev
  opencv-data libgtest-dev libgmock-dev libbenchmark-dev libnanoflann-dev libsqlite3-dev sqlite3 libpng-dev zlib1g-dev
  libegl-dev libopengl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri
  python3 python3-matplotlib python3-numpy
  libfreenect-dev libfreenect-bin python3-open3d python3-yaml
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""
  [[ $(id -u) -ne 0 ]] && SUDO=sudo
  echo "ci/setup.sh: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
