#!/usr/bin/env bash
# Installs the Debian 12 packages granseg builds against, only those missing.
#   scripts/install-deps.sh          what the build and the figures need
#   scripts/install-deps.sh --test   also what the tests need: munge and slurm-wlm, from which
#                                    the Slurm test starts a one-node cluster of its own; the
#                                    clients the interop test reads our files with (h5py,
#                                    MDAnalysis, ASE, ffmpeg's ffprobe), and clang-format for the
#                                    format check; chromium (headless), which the report page test
#                                    opens the page in, and python3-yaml for the workflow test
#   scripts/install-deps.sh --movie  also ffmpeg, for granseg-figure movie
set -euo pipefail
packages=(cmake g++ make pkg-config libeigen3-dev libhdf5-dev hdf5-tools libgsl-dev libboost-dev
          libcgal-dev gnuplot-nox libtomlplusplus-dev libcli11-dev libgtest-dev)
[ "${1:-}" = "--test" ] && packages+=(munge slurm-wlm python3-h5py python3-mdanalysis python3-ase ffmpeg clang-format
                                     chromium python3-yaml)
[ "${1:-}" = "--movie" ] && packages+=(ffmpeg)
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
