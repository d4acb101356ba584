#!/usr/bin/env bash
# Installs the Debian 12 packages microlift builds, tests and runs with (as root, or with
# sudo). Does nothing when they are all present. slurm-wlm, munge and parallel: the study
# tests run a shard of a study on a real single-node Slurm and through GNU parallel. xvfb,
# xterm, xdotool, x11-apps (xwd) and a font: the sixel view tested in a real xterm; kitty and
# Mesa's OpenGL drivers (llvmpipe, the software one, gives kitty its OpenGL 3.3 under Xvfb):
# the kitty graphics view tested in a real kitty.
set -euo pipefail
pkgs=(build-essential cmake pkg-config
      libgsl-dev libnlopt-dev libinih-dev libncurses-dev
      libosmesa6-dev libpng-dev zlib1g-dev libplplot-dev plplot-driver-cairo
      libchafa-dev libglib2.0-dev ffmpeg libpulse-dev pulseaudio pulseaudio-utils
      tmux python3 clang-format
      slurm-wlm munge parallel
      xvfb xterm xdotool x11-apps fonts-dejavu-core kitty libgl1-mesa-dri)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
echo "installing: ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
