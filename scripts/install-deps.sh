#!/usr/bin/env bash
# Installs the Debian 12 packages the build needs, only those missing. Safe to run again.
# Extra package names as arguments are installed too (scripts/fuzz.sh adds clang).
set -euo pipefail
packages=(g++ cmake ninja-build pkg-config libeigen3-dev nlohmann-json3-dev libcli11-dev libgtest-dev
          libvtk9-dev libvtk9-qt-dev qtbase5-dev libqt5charts5-dev libqt5svg5-dev libqt5opengl5-dev
          libosmesa6-dev xvfb xauth libboost-dev libopenmpi-dev openmpi-bin python3 python3-dev pybind11-dev python3-numpy
          ffmpeg)   # ffmpeg: triaxlab-cli animate (optional at run time; its test is skipped without it)
packages+=("$@")
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  # --no-install-recommends: recommends of peer tools can pull paraview, which removes libvtk9-dev.
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
