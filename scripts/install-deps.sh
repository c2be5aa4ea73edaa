#!/usr/bin/env bash
# Installs reckon's build dependencies from Debian 12's packages, only those that are missing.
set -euo pipefail
pkgs=(build-essential cmake libceres-dev libeigen3-dev libgeographiclib-dev libsuitesparse-dev libgtest-dev
      libbenchmark-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libssl-dev gnuplot-nox
      libnetcdf-dev netcdf-bin python3 libhowardhinnant-date-dev tzdata gdal-bin libxml2-utils python3-jsonschema
      clang-14 libclang-rt-14-dev)
# For one test only (cli.slurm_array: a single-node Slurm that it starts and stops itself), so a failure to install
# them is a warning, and that test is then reported as skipped with the package it lacks: 39 packages with their
# recommends, 8.8 MB downloaded, 41 MB installed, 20 s wall with apt on the project's 2-core machine. In CI's
# container (no systemd) no service starts; under systemd the system's munged starts and slurmctld and slurmd stay
# down (their units need /etc/slurm/slurm.conf). The test uses none of them: its daemons have their own
# configuration, ports and MUNGE socket.
optional=(slurm-wlm munge)

# missing <packages...>: those not installed, on one line.
missing() {
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || printf '%s ' "$p"
  done
}
read -r -a required <<< "$(missing "${pkgs[@]}")"
read -r -a wanted <<< "$(missing "${optional[@]}")"
if [ ${#required[@]} -gt 0 ] || [ ${#wanted[@]} -gt 0 ]; then
  sudo_cmd=""; [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  if [ ${#required[@]} -gt 0 ]; then
    echo "installing: ${required[*]}"
    DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${required[@]}"
  fi
  if [ ${#wanted[@]} -gt 0 ]; then
    echo "installing (for cli.slurm_array): ${wanted[*]}"
    DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${wanted[@]}" ||
      echo "warning: could not install ${wanted[*]}; cli.slurm_array will be skipped" >&2
  fi
fi
