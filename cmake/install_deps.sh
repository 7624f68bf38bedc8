#!/usr/bin/env bash
# Installs the Debian 12 packages aniquad needs, only when something is missing.
set -euo pipefail
pkgs=(build-essential cmake ninja-build pkg-config
      libgtest-dev libgmock-dev googletest
      libgmsh-dev libeigen3-dev libopenmpi-dev openmpi-bin
      libhdf5-openmpi-dev hdf5-tools
      libcli11-dev libfmt-dev libspdlog-dev nlohmann-json3-dev libnanoflann-dev
      libcairo2-dev libbenchmark-dev libpugixml-dev
      python3-h5py python3-meshio python3-numpy python3-dolfinx)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
