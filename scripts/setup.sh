#!/usr/bin/env bash
# Installs the Debian 12 packages bbip needs (idempotent; fast when everything is present).
# Runs as root (or through sudo when available). Nothing is downloaded from anywhere but Debian.
set -euo pipefail

PACKAGES=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev libccd-dev libfcl-dev libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libyaml-cpp-dev liburdfdom-dev liborocos-kdl-dev
  python3-numpy python3-scipy python3-matplotlib python3-sklearn python3-torch
  valgrind
  user-mode-linux kmod iproute2 can-utils python3-can python3-canmatrix
  g++-aarch64-linux-gnu qemu-user libc6-dev:arm64 libccd-dev:arm64 libgtest-dev:arm64
  libgmock-dev:arm64
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
# The aarch64 preset's libraries come from Debian's arm64 packages (multiarch).
if ! dpkg --print-foreign-architectures | grep -qx arm64; then $SUDO dpkg --add-architecture arm64; fi
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
