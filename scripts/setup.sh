#!/usr/bin/env bash
# Installs what kinerr needs to build, test and benchmark on Debian 12 (run as root).
# Idempotent: packages that are already present are left alone. clang-14 with libclang-rt-14-dev
# (libFuzzer and the sanitizer runtimes) and llvm-14 (llvm-symbolizer, for readable reports) are
# for scripts/fuzz.sh, clang-format-14 for the format test; urdfdom reads URDF arms, Orocos KDL
# (LGPL, tests only) checks their forward kinematics; GNU parallel, pandas, nbconvert and
# ipykernel are for the sweep, Python and notebook tests; slurmctld and slurmd (with their
# dependencies munge and slurm-client) for the one-node Slurm array of tests/cli/test_sweep.sh
# (scripts/slurm-one-node.sh starts its own daemons with their own configuration, key and ports,
# whether or not the system's services run).
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libcairo2-dev fonts-dejavu-core libboost-math-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  pybind11-dev python3-pybind11 python3-dev
  python3-numpy python3-scipy python3-matplotlib python3-mpmath python3-pytest
  clang-14 libclang-rt-14-dev llvm-14 clang-format-14
  liburdfdom-dev liborocos-kdl-dev
  parallel python3-pandas jupyter-nbconvert python3-ipykernel
  slurmctld slurmd
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
