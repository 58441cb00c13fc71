#!/usr/bin/env bash
# Set-up on a fresh Debian machine: system packages (compiler, CMake, Eigen 3 from
# libeigen3-dev), a virtual environment at .venv, and `pip install .` (which builds the C
# library through CMake and installs it inside the foptsmc package).
set -euo pipefail
cd "$(dirname "$0")/.."

apt_packages=(build-essential cmake libeigen3-dev python3 python3-venv python3-dev)
missing=()
for pkg in "${apt_packages[@]}"; do
  dpkg -s "$pkg" >/dev/null 2>&1 || missing+=("$pkg")
done
# python3 may come from elsewhere (pyenv, ...): then Debian's python3-* are not needed.
if command -v python3 >/dev/null && python3 -c 'import venv, ensurepip' 2>/dev/null; then
  missing=($(printf '%s\n' "${missing[@]}" | grep -v '^python3' || true))
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}"
fi

if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q ".[test]"
echo "setup: foptsmc $(.venv/bin/python -c 'import foptsmc; print(foptsmc.__version__)') installed in .venv"
