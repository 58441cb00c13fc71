#!/usr/bin/env bash
# Set-up on a fresh Debian machine: system packages (compiler, CMake, pkg-config, Eigen 3
# from libeigen3-dev), a virtual environment at .venv, and `pip install .` (which builds
# the C library through CMake and installs it inside the foptsmc package).
#
# Missing Debian packages are installed with apt-get: directly as root, else through sudo
# (without a password, or with one typed at a terminal).  Without either, the script names
# the missing packages and the command to run as root, and exits 1.
set -euo pipefail
cd "$(dirname "$0")/.."

apt_packages=(build-essential cmake pkg-config libeigen3-dev python3 python3-venv python3-dev)
# Videos of runs (foptsmc.video): headless OpenGL through Mesa's EGL, OSMesa as the fallback;
# the run report's test in a real browser (tests/test_report.py): Debian's headless chromium.
apt_packages+=(libegl1 libgl1-mesa-dri libegl-mesa0 libosmesa6 chromium)

installed() {  # a package counts only when dpkg says "install ok installed"
  dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q 'install ok installed'
}

missing=()
for pkg in "${apt_packages[@]}"; do
  installed "$pkg" || missing+=("$pkg")
done
# python3 may come from elsewhere (pyenv, ...): then Debian's python3-* are not needed.
if command -v python3 >/dev/null && python3 -c 'import venv, ensurepip' 2>/dev/null; then
  kept=()
  for pkg in ${missing[@]+"${missing[@]}"}; do
    case "$pkg" in python3*) ;; *) kept+=("$pkg") ;; esac
  done
  missing=(${kept[@]+"${kept[@]}"})
fi

if [ ${#missing[@]} -gt 0 ]; then
  install_cmd="apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y ${missing[*]}"
  as_root=()
  if [ "$(id -u)" -eq 0 ]; then
    :
  elif command -v sudo >/dev/null 2>&1 && { sudo -n true 2>/dev/null || [ -t 0 ]; }; then
    as_root=(sudo)  # passwordless, or a person at the terminal who can type the password
  else
    if command -v sudo >/dev/null 2>&1; then
      why="you are not root and sudo needs a password but there is no terminal to type it"
    else
      why="you are not root and sudo is not installed"
    fi
    {
      echo "setup: missing Debian packages: ${missing[*]}"
      echo "setup: cannot install them: $why."
      echo "setup: run this as root, then run this script again:"
      echo "    $install_cmd"
    } >&2
    exit 1
  fi
  echo "setup: installing Debian packages: ${missing[*]}"
  ${as_root[@]+"${as_root[@]}"} apt-get update -qq
  ${as_root[@]+"${as_root[@]}"} env DEBIAN_FRONTEND=noninteractive \
    apt-get install -y -qq "${missing[@]}"
fi

if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
# Built without build isolation (scripts/build_env.sh: later builds are then incremental).
. scripts/build_env.sh
fop_build_requires
fop_pip install -q ".[test]"
echo "setup: foptsmc $(.venv/bin/python -c 'import foptsmc; print(foptsmc.__version__)') installed in .venv"
