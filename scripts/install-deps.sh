#!/usr/bin/env bash
# Installs the Debian 12 packages granseg builds against, only those missing.
set -euo pipefail
packages=(cmake g++ make pkg-config libeigen3-dev libhdf5-dev hdf5-tools libgsl-dev libboost-dev
          libcgal-dev gnuplot-nox libtomlplusplus-dev libcli11-dev libgtest-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "granseg: installing missing packages: ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
