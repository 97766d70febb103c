#!/usr/bin/env bash
# On a machine with a real GPU, from the bundle bench/gpu_bundle.sh made (.gpu/, carried there):
# the Vulkan devices, then bench_corners, bench_latency and bench_device_prepare, their JSON
# written to $OUT.
#
#   bash bench/gpu_run.sh            # the device tool: carry [".gpu"], command "bash bench/gpu_run.sh"
set -uo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-.}"
export LD_LIBRARY_PATH="$PWD/.gpu/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
# The programs need glibc 2.36 (Debian 12's); where the machine's is older, or where
# IMD_BUNDLED_GLIBC=1 asks for it, they run under the bundle's own loader and glibc.
host_glibc=$(getconf GNU_LIBC_VERSION 2>/dev/null | awk '{print $2}')
bundled_glibc=${IMD_BUNDLED_GLIBC:-0}
if [ "$(printf '%s\n2.36\n' "${host_glibc:-0}" | sort -V | head -1)" != 2.36 ]; then bundled_glibc=1; fi
echo "machine's glibc: ${host_glibc:-unknown}; the bundle's glibc used: $bundled_glibc"
run() {
  local program=".gpu/bin/$1"
  shift
  if [ "$bundled_glibc" = 1 ]; then
    .gpu/glibc/ld-linux-x86-64.so.2 --library-path "$PWD/.gpu/glibc:$LD_LIBRARY_PATH" "$program" "$@"
  else
    "$program" "$@"
  fi
}
# Where the device image keeps NVIDIA's Vulkan driver (the device tool's notes).
nvidia_icd=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
if [ -f "$nvidia_icd" ]; then export VK_DRIVER_FILES="$nvidia_icd" VK_ICD_FILENAMES="$nvidia_icd"; fi
nvidia-smi --query-gpu=name,driver_version,clocks.sm,clocks.max.sm --format=csv 2>&1 | tee "$out/gpu.txt"
run imd devices 2>&1 | tee -a "$out/gpu.txt"
run bench_corners --data .gpu/data --rounds 5 --json "$out/bench-corners.json"
run bench_latency --json "$out/bench-latency.json"
run bench_device_prepare --data .gpu/data --rounds 5 --json "$out/bench-device-prepare.json"
