#!/usr/bin/env bash
# Install every Debian 12 package fragkit needs to build, test and render (run as root).
# Idempotent: packages already present are left alone, so it is cheap on a prepared machine.
set -euo pipefail
packages=(cmake g++ make binutils pkg-config libeigen3-dev libcgal-dev libhdf5-dev hdf5-tools
          libgtest-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
          libvtk9-dev libegl-dev libegl-mesa0 libgl1-mesa-dri python3-h5py
          python3-dev python3-numpy pybind11-dev python3-pytest
          python3-matplotlib jupyter-nbconvert python3-ipykernel
          chromium ffmpeg libopenmpi-dev openmpi-bin)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# The viewer's build bundles three.js with npm (viewer/): Node.js and npm from Debian unless the
# machine already has them (a NodeSource nodejs ships its own npm and conflicts with Debian's).
command -v node >/dev/null || missing+=(nodejs)
command -v npm >/dev/null || missing+=(npm)
if ((${#missing[@]})); then
  echo "fragkit: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}"
fi
