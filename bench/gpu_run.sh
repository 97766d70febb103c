#!/usr/bin/env bash
# On a machine with a real GPU, from the bundle bench/gpu_bundle.sh made (.gpu/, carried there):
# the Vulkan devices, then bench_corners and bench_latency, their JSON written to $OUT.
#
#   bash bench/gpu_run.sh            # the device tool: carry [".gpu"], command "bash bench/gpu_run.sh"
set -uo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-.}"
export LD_LIBRARY_PATH="$PWD/.gpu/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
# Where the device image keeps NVIDIA's Vulkan driver (the device tool's notes).
nvidia_icd=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
if [ -f "$nvidia_icd" ]; then export VK_DRIVER_FILES="$nvidia_icd" VK_ICD_FILENAMES="$nvidia_icd"; fi
nvidia-smi --query-gpu=name,driver_version,clocks.sm,clocks.max.sm --format=csv 2>&1 | tee "$out/gpu.txt"
.gpu/bin/imd devices 2>&1 | tee -a "$out/gpu.txt"
.gpu/bin/bench_corners --data .gpu/data --rounds 5 --json "$out/bench-corners.json"
.gpu/bin/bench_latency --json "$out/bench-latency.json"
