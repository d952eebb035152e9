#!/usr/bin/env bash
# Installs every dependency of lagrsim from Debian 12's archive. Idempotent: packages that are
# already installed are not fetched again, and apt is only called when something is missing.
set -euo pipefail
PKGS=(
  build-essential cmake ninja-build pkg-config
  libmujoco-dev libembree-dev libosmesa6-dev libopencv-dev libsvm-dev libyaml-cpp-dev
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev libtorch-dev libopenblas0-pthread
  libsndfile1-dev libcli11-dev
  clang-format  # tests/format_check.sh holds every C++ file to .clang-format
  chromium  # the HTML report's test renders the page headless (tests/report/report_cli.sh)
  libqhull-dev  # mujoco's CMake config names /usr/include/libqhull_r
  slurm-wlm munge  # the sweep tests start a one-node Slurm on loopback (docs/sweeps.md)
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PKGS[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
