#!/usr/bin/env bash
# Installs reckon's build dependencies from Debian 12's packages, only those that are missing.
set -euo pipefail
pkgs=(build-essential cmake libceres-dev libeigen3-dev libgeographiclib-dev libsuitesparse-dev libgtest-dev
      libbenchmark-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libssl-dev gnuplot-nox
      libnetcdf-dev netcdf-bin python3 libhowardhinnant-date-dev tzdata gdal-bin
      clang-14 libclang-rt-14-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo_cmd=""; [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}"
fi
