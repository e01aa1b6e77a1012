#!/usr/bin/env bash
# Installs what OctreeVolume needs on Debian 12 (run as root), then checks that every tool,
# library and runtime file the build, the tests, the sanitizer and fuzzing runs and the demo use
# is there, and stops at once naming the package of anything missing (so a machine without,
# say, the TSan runtime fails here and not after 20 minutes of building).
# Safe to run again: apt-get only installs what is missing.
#
# Every package is named explicitly, also those that another one only *recommends* (apt-get
# --no-install-recommends skips them; a fresh machine has none): clang-14 merely recommends
# libclang-rt-14-dev, which holds the sanitizer and libFuzzer runtimes. The set of -dev packages
# is what find_package(ParaView) of Debian's ParaView 5.11 SDK needs (its config looks up every
# third-party library VTK links).
set -euo pipefail

packages=(
  # Compilers and build tools; the project enables C and C++.
  cmake ninja-build gcc g++ pkg-config clang-format
  # Kernel tests and SIMD.
  libgtest-dev libpng-dev libhwy-dev
  # Sanitizers: GCC's ASan, LSan (also preloaded into pvpython by the leak check) and UBSan
  # runtimes; clang-14 with its runtimes (TSan, libFuzzer) and LLVM's OpenMP with Archer.
  libasan8 liblsan0 libubsan1
  clang-14 libclang-rt-14-dev libomp-14-dev
  # ParaView: GUI, pvpython, pvbatch, pvserver, the SDK; MPI.
  paraview paraview-dev python3-paraview python3 python3-numpy
  libopenmpi-dev openmpi-bin python3-mpi4py
  # Benchmark plots; real volumes (the demo's and the benchmark's T1 MRI).
  python3-matplotlib insighttoolkit5-examples
  # Rendering without a screen: Xvfb, Mesa's software OpenGL.
  xvfb xauth libgl1-mesa-dri libgl-dev
  # What find_package(ParaView) looks up.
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
else
  echo "install-dependencies: installing ${#missing[@]} packages: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    SUDO=sudo
  else
    SUDO=
  fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi

# The files the scripts and tests use, each with the package that provides it. A glob matches
# when at least one file does (clang's runtime folder carries its patch version).
required=(
  "/usr/bin/cmake cmake"
  "/usr/bin/ninja ninja-build"
  "/usr/bin/gcc gcc"
  "/usr/bin/g++ g++"
  "/usr/bin/clang++-14 clang-14"
  "/usr/bin/clang-format clang-format"
  "/usr/lib/gcc/x86_64-linux-gnu/12/libasan.so libasan8"
  "/usr/lib/x86_64-linux-gnu/liblsan.so.0 liblsan0"
  "/usr/lib/gcc/x86_64-linux-gnu/12/libubsan.so libubsan1"
  "/usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.tsan-x86_64.a libclang-rt-14-dev"
  "/usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a libclang-rt-14-dev"
  "/usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.asan-x86_64.a libclang-rt-14-dev"
  "/usr/lib/llvm-14/lib/libomp.so libomp-14-dev"
  "/usr/lib/llvm-14/lib/libarcher.so libomp-14-dev"
  "/usr/lib/x86_64-linux-gnu/libgtest.a libgtest-dev"
  "/usr/include/hwy/highway.h libhwy-dev"
  "/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11/paraview-config.cmake paraview-dev"
  "/usr/bin/pvpython python3-paraview"
  "/usr/bin/pvbatch paraview"
  "/usr/bin/pvserver paraview"
  "/usr/bin/paraview paraview"
  "/usr/bin/python3 python3"
  "/usr/lib/python3/dist-packages/numpy/__init__.py python3-numpy"
  "/usr/lib/python3/dist-packages/matplotlib/__init__.py python3-matplotlib"
  "/usr/lib/python3/dist-packages/mpi4py/__init__.py python3-mpi4py"
  "/usr/bin/mpirun openmpi-bin"
  "/usr/lib/x86_64-linux-gnu/openmpi/include/mpi.h libopenmpi-dev"
  "/usr/bin/Xvfb xvfb"
  "/usr/bin/xvfb-run xvfb"
  "/usr/bin/xauth xauth"
  "/usr/lib/x86_64-linux-gnu/dri/swrast_dri.so libgl1-mesa-dri"
  "/usr/share/doc/insighttoolkit5-examples/examples/Data/KmeansTest_T1UCharRaw.nii.gz insighttoolkit5-examples"
)
absent=()
for entry in "${required[@]}"; do
  pattern="${entry% *}"
  package="${entry##* }"
  # shellcheck disable=SC2086 # the pattern is meant to glob
  found=$(compgen -G "$pattern" || true)
  [ -n "$found" ] || absent+=("$pattern (package $package)")
done
if [ "${#absent[@]}" -ne 0 ]; then
  echo "install-dependencies: missing after installation:"
  printf '  %s\n' "${absent[@]}"
  exit 1
fi
echo "install-dependencies: all ${#required[@]} required files present"
