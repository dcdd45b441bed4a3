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
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
  dpkg-dev
  clang-14 libclang-rt-14-dev
)
# The Cortex-M7 preset builds libccd from Debian's source package of it (there is no
# arm-none-eabi binary package): `apt-get source`, from Debian's archive like the rest.
CCD_SOURCE_ROOT=/usr/local/src/bbip
CCD_SOURCE_DIR=$CCD_SOURCE_ROOT/libccd-2.1
DEB_SRC_LIST=/etc/apt/sources.list.d/bbip-debian-src.sources

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

fetch_ccd_source() {
  [ -f "$CCD_SOURCE_DIR/src/ccd.c" ] && return 0
  echo "setup: fetching Debian's source package libccd into $CCD_SOURCE_ROOT"
  if ! grep -rqs '^Types:.*deb-src' /etc/apt/sources.list.d/ && ! grep -qs '^deb-src' /etc/apt/sources.list; then
    printf '%s\n' 'Types: deb-src' 'URIs: http://deb.debian.org/debian' 'Suites: bookworm' \
      'Components: main' 'Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg' |
      $SUDO tee "$DEB_SRC_LIST" > /dev/null
    $SUDO apt-get update -qq
  fi
  $SUDO mkdir -p "$CCD_SOURCE_ROOT"
  (cd "$CCD_SOURCE_ROOT" && $SUDO apt-get source -qq "libccd=$(dpkg-query -W -f='${source:Version}\n' libccd-dev | head -n 1)" 2>&1 | grep -v '^W: Download is performed unsandboxed' || true)
  [ -f "$CCD_SOURCE_DIR/src/ccd.c" ] || { echo "setup: apt-get source libccd failed" >&2; exit 1; }
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  fetch_ccd_source
  exit 0
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
# The aarch64 preset's libraries come from Debian's arm64 packages (multiarch).
if ! dpkg --print-foreign-architectures | grep -qx arm64; then $SUDO dpkg --add-architecture arm64; fi
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fetch_ccd_source
