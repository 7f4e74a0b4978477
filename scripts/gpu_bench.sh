#!/usr/bin/env bash
# The wgpu backend's benchmark on a real GPU, side by side with the CPU backend: builds
# release, prints the adapter, then
#   1. bench_32k scaled to 32k, 262k and 1M fluid particles, WCSPH and DFSPH, both backends
#      (the CPU only up to 262k unless GPU_BENCH_CPU_1M=1: at 1M it takes minutes);
#   2. the dam break (pipelines/dam_break.ron) scaled to 1M fluid particles with DFSPH on the
#      GPU: wall seconds per simulated second, the figure the issue's target is in;
#   3. one GPU step at 10M fluid particles (fits, or the limit that stops it).
# Every line is `spherode bench sph`'s own output. It runs in well under 10 minutes on an
# H100 machine (16 cores): the build takes most of it.
#
#   scripts/gpu_bench.sh            # everything
#   GPU_BENCH_STEPS=10 scripts/gpu_bench.sh
set -euo pipefail
cd "$(dirname "$0")/.."
steps="${GPU_BENCH_STEPS:-20}"

cargo build --release -p spherode
bin=target/release/spherode
export SPHERODE_REQUIRE_GPU=1

echo "== 1. bench_32k: cpu and wgpu, wcsph and dfsph"
"$bin" bench sph --backend cpu,wgpu --pressure-solver wcsph,dfsph --neighbor-search sorted_grid \
  --particles 32768,262144 --steps "$steps"
if [ "${GPU_BENCH_CPU_1M:-0}" = 1 ]; then
  "$bin" bench sph --backend cpu,wgpu --pressure-solver wcsph,dfsph --neighbor-search sorted_grid \
    --particles 1048576 --steps "$steps"
else
  "$bin" bench sph --backend wgpu --pressure-solver wcsph,dfsph --particles 1048576 --steps "$steps"
fi

echo "== 2. dam break at 1M fluid particles, dfsph on the GPU"
"$bin" bench sph --pipeline pipelines/dam_break.ron --backend wgpu --pressure-solver dfsph \
  --particles 1048576 --steps "$steps"

echo "== 3. one step at 10M fluid particles on the GPU"
"$bin" bench sph --backend wgpu --pressure-solver wcsph --particles 10000000 --steps 1 --warmup 1
