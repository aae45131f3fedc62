#!/usr/bin/env bash
# Installs the Debian 12 packages cellmatrix needs, if any is missing (run as root).
# Every package and the reason for it is listed in README.md ("Dependencies").
#   scripts/install-deps.sh        what building, running and testing need
#   scripts/install-deps.sh fuzz   those and clang with its libFuzzer runtime (make libfuzzer)
set -euo pipefail
packages=(
  build-essential cmake git pkg-config
  libtomlplusplus-dev libcli11-dev libfmt-dev libpng-dev zlib1g-dev nlohmann-json3-dev
  libpugixml-dev
  libsuitesparse-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-format
  python3-matplotlib python3-numpy
  python3-dev python3-pybind11 python3-pandas python3-pytest
  jupyter-nbconvert python3-ipykernel help2man
  ffmpeg chromium python3-vtk9
  libfreetype-dev fonts-dejavu-core
  libopenmpi-dev openmpi-bin
  libboost-dev
)
if [ "${1:-}" = "fuzz" ]; then
  packages+=(clang libclang-rt-14-dev)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "installing: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "error: missing packages (${missing[*]}); run as root or install them with apt-get" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
