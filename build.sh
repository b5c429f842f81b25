#!/usr/bin/env bash
# mixtool set-up: installs missing Debian packages, builds, then
#   ./build.sh report   runs `mixtool report` over datasets/ into reports/
#   ./build.sh test     builds and runs the whole test suite (what .ci/run calls)
#   ./build.sh asan     the test suite under AddressSanitizer + UBSan
#   ./build.sh fuzz [SECONDS]  builds the libFuzzer targets (clang) and runs each for SECONDS (60)
#   ./build.sh build    only builds (release)
set -euo pipefail
cd "$(dirname "$0")"
what=${1:-report}

packages=(build-essential cmake ninja-build pkg-config libeigen3-dev libgsl-dev libboost-dev libfmt-dev
          libcli11-dev catch2 nlohmann-json3-dev gnuplot-nox libbenchmark-dev libtoml11-dev
          help2man dpkg-dev)  # the man page; dpkg-shlibdeps for cpack -G DEB
# MPI for `mpirun`/`srun mixtool design` (optional at build time; the suite runs mpirun).
packages+=(libopenmpi-dev openmpi-bin)
# The Python module (python/) and its tests.
packages+=(pybind11-dev python3-dev python3-numpy python3-pytest)
# `mixtool report --xlsx` (optional at build time; without it --xlsx says so).
packages+=(libxlsxwriter-dev)
# The test suite opens the report in headless Chromium, reads the PDF's text and
# compiles TeX output with pdflatex.
[ "$what" = test ] && packages+=(chromium poppler-utils texlive-latex-base)
# The fuzz targets: clang with libFuzzer, and clang's OpenMP runtime (libmix's DEM).
[ "$what" = fuzz ] && packages+=(clang-14 libclang-rt-14-dev libomp-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "build.sh: installing Debian packages: ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

preset=release
[ "$what" = asan ] && preset=asan
[ "$what" = fuzz ] && preset=fuzz
cmake --preset "$preset" >/dev/null
build_preset=$preset
[ "$what" = report ] && build_preset=report  # mixtool, libmix, the man page, the Python module: no tests, no benches
cmake --build --preset "$build_preset" -j "$(nproc)"

case "$what" in
  build) ;;
  report) ./build/release/tools/mixtool report datasets -o reports ;;
  test|asan) ctest --preset "$preset" ;;
  fuzz) fuzz/run.sh "${2:-60}" ;;
  *) echo "build.sh: unknown target '$what' (report|test|asan|fuzz|build)" >&2; exit 2 ;;
esac
