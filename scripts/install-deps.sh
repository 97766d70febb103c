#!/usr/bin/env bash
# Installs the Debian packages imd builds, tests and runs with, when any is missing; with the
# argument `fuzz`, also clang and libFuzzer for make fuzz.
# Idempotent: a machine that has them all is left alone (no apt-get call at all).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libgtest-dev libgmock-dev
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools
  glslang-tools spirv-tools
  libeigen3-dev libsvm-dev libsvm-tools libssl-dev
  liblz4-dev libzstd-dev libflatbuffers-dev flatbuffers-compiler libhdf5-dev hdf5-filter-plugin-blosc-serial
  libcli11-dev nlohmann-json3-dev libpng-dev gnuplot-nox jq
  python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib python3-h5py
  doxygen graphviz
  # ROS bags: sqlite3 (ROS 2 .db3) and bz2 (ROS 1 chunks); the tests write bags with Debian's
  # python3-rosbag (lz4 through python3-roslz4) and MCAP chunks with zstandard and lz4.
  libsqlite3-dev libbz2-dev
  python3-rosbag python3-genpy python3-sensor-msgs python3-roslz4 python3-zstandard python3-lz4
  dpkg-dev file  # cpack -G DEB: dpkg-shlibdeps, and file to find the ELF files it reads
  # The ROS 1 node (ros/, docs/ros.md) and its test: roscpp and the message packages, roscore
  # (python3-roslaunch), rospy and the Python messages the test reads.
  libroscpp-dev libtopic-tools-dev libsensor-msgs-dev libstd-msgs-dev libvisualization-msgs-dev libdiagnostic-msgs-dev
  libgeometry-msgs-dev rosout python3-roslaunch python3-rospy python3-rosgraph python3-std-msgs python3-diagnostic-msgs
)
[ "${1:-}" = fuzz ] && packages+=(clang libfuzzer-14-dev)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages and not root; run as root or install: ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
