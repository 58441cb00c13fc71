#!/usr/bin/env bash
# Set-up of the embedded builds (docs/embedded.md): the Debian packages of the cross tools
# and emulators -- gcc-arm-none-eabi 12.2 with newlib and its C++ library (Cortex-M7,
# Cortex-M4F), qemu-system-arm 7.2 (mps2 boards), gcc/g++-aarch64-linux-gnu and qemu-user
# (static aarch64 Linux programs).  Installs only what is missing: directly as root, else
# through sudo; without either it prints the command and exits 1.  Not part of
# scripts/setup.sh (the host build needs none of it); .ci/run calls it.
set -euo pipefail
packages=(gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib
          qemu-system-arm gcc-aarch64-linux-gnu g++-aarch64-linux-gnu qemu-user)
missing=()
for pkg in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed' \
    || missing+=("$pkg")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup_embedded: cross tools present ($(arm-none-eabi-gcc -dumpversion), $(qemu-system-arm --version | head -n1))"
  exit 0
fi
if [ "$(id -u)" -eq 0 ]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
else
  echo "setup_embedded: missing ${missing[*]}; as root run:"
  echo "    apt-get update && apt-get install -y ${missing[*]}"
  exit 1
fi
echo "setup_embedded: installing ${missing[*]}"
${as_root[@]+"${as_root[@]}"} apt-get update -qq
${as_root[@]+"${as_root[@]}"} env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
