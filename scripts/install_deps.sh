#!/usr/bin/env bash
# Installs the Debian 12 packages uneven needs (idempotent: does nothing when all are present).
# Every package is justified in README.md, section "Dependencies".
set -euo pipefail

packages=(
  build-essential cmake git pkg-config
  libpcl-dev libeigen3-dev libnlopt-cxx-dev libompl-dev libyaml-cpp-dev
  libcli11-dev libspdlog-dev libfmt-dev libtbb-dev libxxhash-dev libnanoflann-dev
  libgtest-dev libgmock-dev libbullet-dev libgdal-dev
  python3 python3-matplotlib ompl-demos parallel
  clang libclang-rt-14-dev clang-format clang-tidy
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "install_deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
