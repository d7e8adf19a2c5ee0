#!/usr/bin/env bash
# Installs the Debian packages robotune needs; installs nothing that is already present.
# Usage: scripts/setup.sh            (as root, or with sudo available)
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev            # Eigen 3.4
  libceres-dev             # Ceres 2.1 (Ceres::ceres)
  coinor-libipopt-dev      # Ipopt 3.11 (pkg-config ipopt, headers under coin/)
  libnlopt-cxx-dev         # NLopt 2.7 with the C++ API nlopt.hpp
  libgtest-dev googletest  # GoogleTest 1.12
  libbenchmark-dev         # Google Benchmark 1.7
  libyaml-cpp-dev          # problem files
  libcli11-dev             # command line
  nlohmann-json3-dev       # --json output
  liborocos-kdl-dev        # Orocos KDL: test oracle and benchmark peer
  liburdfdom-dev           # URDF parser of the robot loader
  libkdl-parser-dev        # URDF → KDL tree for the chain tests and benchmarks
  libdart-dev libdart-utils-urdf-dev  # DART: benchmark peer reading the same URDF
  libopenmpi-dev openmpi-bin  # MPI: robotune bench over the ranks of mpirun or srun
  libpagmo-dev             # pagmo2: population optimizers (pagmo_cmaes, pagmo_sade, …)
  gnuplot-nox              # figures (pngcairo, svg)
  clang                    # libFuzzer targets
  ccache                   # CI: the build without the optional backends reuses the full build's objects
  ninja-build              # CI: one build graph over all targets keeps both cores busy (.ci/run)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed" >&2
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
