#!/usr/bin/env bash
# Installs what OctreeVolume needs on Debian 12 (run as root). Safe to run again: apt-get only
# installs what is missing. The package set is what find_package(ParaView) of Debian's
# ParaView 5.11 SDK needs (its config looks up every third-party library VTK links).
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config clang-format
  libgtest-dev libpng-dev
  clang-14 libomp-14-dev libclang-rt-14-dev libhwy-dev
  paraview paraview-dev python3-paraview python3-numpy
  libopenmpi-dev openmpi-bin python3-mpi4py
  python3-matplotlib insighttoolkit5-examples
  xvfb xauth libgl1-mesa-dri libgl-dev
  qtbase5-dev qttools5-dev libqt5opengl5-dev libqt5svg5-dev qtxmlpatterns5-dev-tools libqt5x11extras5-dev
  libhdf5-mpi-dev libhdf5-openmpi-dev libutfcpp-dev libboost-dev libexpat1-dev libeigen3-dev
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev libavdevice-dev
  libfreetype-dev libgdal-dev libgl2ps-dev libglew-dev libjpeg-dev liblz4-dev liblzma-dev
  libxml2-dev libnetcdf-dev python3-dev libtheora-dev libogg-dev libtiff-dev libx11-dev
  zlib1g-dev libdouble-conversion-dev libxt-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-dependencies: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-dependencies: installing ${#missing[@]} packages: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
else
  SUDO=
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
