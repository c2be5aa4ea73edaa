#!/usr/bin/env bash
# Installs reckon's build dependencies from Debian 12's packages, only those that are missing.
set -euo pipefail
pkgs=(build-essential cmake libceres-dev libeigen3-dev libgeographiclib-dev libsuitesparse-dev libgtest-dev
      libbenchmark-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libssl-dev gnuplot-nox
      libnetcdf-dev netcdf-bin python3 libhowardhinnant-date-dev tzdata gdal-bin
      clang-14 libclang-rt-14-dev
      slurm-wlm munge)
# slurm-wlm and munge are for one test only (cli.slurm_array: a single-node Slurm that it starts and stops itself):
# 39 packages with their recommends, 8.8 MB downloaded, 41 MB installed, 20 s wall with apt on the project's 2-core
# machine. In CI's container (no systemd) no service starts; under systemd the system's munged starts and slurmctld
# and slurmd stay down (their units need /etc/slurm/slurm.conf). The test uses none of them: its daemons have their
# own configuration, ports and MUNGE socket.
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
