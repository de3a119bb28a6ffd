#!/usr/bin/env bash
# Installs every build and test dependency of framefield from Debian packages.
# Idempotent: packages that are already installed are not touched, and nothing
# is fetched when nothing is missing. Run as root (or with sudo available).
# Extra package names given as arguments are installed the same way (tests/fuzz/run.sh
# passes the clang runtimes it needs).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libopenimageio-dev openimageio-tools libpng-dev libjpeg-dev
  libopencv-imgproc-dev libopencv-core-dev
  libsuitesparse-dev
  libcli11-dev nlohmann-json3-dev
  libgtest-dev
  parallel
  # frameview (GLFW + OpenGL 3.3 + Dear ImGui, whose libimgui.a has the GLFW and OpenGL3
  # backends) and its tests: a private Xvfb with Mesa's software OpenGL, xdotool's mouse.
  libglfw3-dev libimgui-dev libstb-dev libgl-dev libgl1-mesa-dri libglx-mesa0
  xvfb xauth xdotool
)
packages+=("$@")

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
