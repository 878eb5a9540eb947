#!/usr/bin/env bash
# Installs formsim's build and run dependencies from Debian 12's archive.
# Idempotent: packages already present are not reinstalled, and apt is only
# called when something is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ninja-build  # ninja: the build tool setup.sh configures
  libmujoco-dev libqhull-dev        # MuJoCo 2.2.2; its CMake config needs qhull
  libmujoco-samples                 # mujoco-testxml (a test checks the exported scene), mujoco-simulate
  libeigen3-dev
  libosmesa6-dev                    # off-screen OpenGL for rendering
  libpng-dev                        # PNG frames and stills (its archive and zlib1g-dev's: the formsim program links them statically)
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libpugixml-dev                    # MJCF airframe import (mujoco/mjcf_import.cpp)
  ffmpeg                            # video encoding (ffmpeg, ffprobe)
  python3-matplotlib python3-numpy  # figures (formsim plot)
  python3-dev python3-pybind11 python3-pytest  # the Python module (python/) and its tests
  clang libclang-rt-14-dev          # libFuzzer and its sanitizer runtimes (scripts/ci-extra.sh)
  slurm-wlm munge                   # slurmctld, slurmd, the clients: the localhost Slurm of the
                                    # cluster test (scripts/slurm/localhost-cluster.sh)
  parallel                          # GNU parallel, the other cluster test
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present" >&2
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
