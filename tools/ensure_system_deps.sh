#!/usr/bin/env bash
# System libraries the Python packages need: Open3D imports only with libusb-1.0-0;
# MuJoCo's headless renderer needs EGL (libegl1, libgl1, mesa's software driver).
set -euo pipefail
need=()
dpkg -s libusb-1.0-0 >/dev/null 2>&1 || need+=(libusb-1.0-0)
dpkg -s libegl1 >/dev/null 2>&1 || need+=(libegl1)
dpkg -s libgl1 >/dev/null 2>&1 || need+=(libgl1)
dpkg -s libegl-mesa0 >/dev/null 2>&1 || need+=(libegl-mesa0)
dpkg -s libgomp1 >/dev/null 2>&1 || need+=(libgomp1)
if [ ${#need[@]} -gt 0 ]; then
  echo "installing system packages: ${need[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}"
fi
