#!/usr/bin/env bash
# Installs everything facetrack needs to build and test, from Debian packages.
# Idempotent: re-running it on a machine that has everything is a quick no-op.
# Run as root (or with sudo) on Debian 12.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  clang libclang-rt-14-dev llvm
  libopencv-dev libopencv-contrib-dev opencv-data
  libeigen3-dev libv4l-dev libhidapi-dev
  googletest libgtest-dev
  mono-mcs mono-runtime libmono-system-core4.0-cil
  python3 python3-numpy python3-pytest
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all Debian packages present"
fi

# The python3 first on PATH may not be Debian's (pyenv, venv): give it numpy and
# pytest too, so the binding tests run with whichever interpreter `make test` finds.
if ! python3 -c "import numpy, pytest" 2>/dev/null; then
  echo "install-deps: adding numpy and pytest to $(command -v python3)"
  python3 -m pip install --quiet numpy pytest
fi

# python-osc: the independent OSC decoder the VMC sender's receiver test uses (tests/output).
if ! python3 -c "import pythonosc" 2>/dev/null; then
  echo "install-deps: adding python-osc to $(command -v python3)"
  python3 -m pip install --quiet python-osc
fi
