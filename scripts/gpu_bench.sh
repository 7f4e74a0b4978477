#!/usr/bin/env bash
# The wgpu backend's benchmark on a real GPU, side by side with the CPU backend: builds
# release, prints the adapter, then
#   1. bench_32k scaled to 32k, 262k and 1M fluid particles, WCSPH and DFSPH, both backends
#      (the CPU only up to 262k unless GPU_BENCH_CPU_1M=1: at 1M it takes minutes);
#   2. SPlisHSPlasH's dam break (pipelines/dam_break_splash.ron) scaled to 1M fluid
#      particles, DFSPH on the GPU: wall seconds per simulated second, the figure the
#      issue's target is in;
#   3. one GPU step at 10M fluid particles (or, on a device too small, the limit that stops
#      it and how many particles fit);
#   4. the main demo (pipelines/spot_erosion.ron, erosion on the device) at its full
#      resolution (~100k water, ~17k solid), 0.5 s simulated, on the GPU: its summary.
# Every line is spherode's own output (`bench sph`, then the run's JSON summary). It runs
# in well under 10 minutes on an H100 machine (16 cores): the build takes most of it.
#
#   scripts/gpu_bench.sh            # everything
#   GPU_BENCH_STEPS=10 scripts/gpu_bench.sh
#   GPU_BENCH_SIZES=8192 GPU_BENCH_LARGE=32768 GPU_BENCH_HUGE=65536 GPU_BENCH_DEMO_SPACING=0.02 \
#     scripts/gpu_bench.sh
#                                   # the same runs, small enough for a software adapter
set -euo pipefail
cd "$(dirname "$0")/.."
steps="${GPU_BENCH_STEPS:-20}"
sizes="${GPU_BENCH_SIZES:-32768,262144}"
large="${GPU_BENCH_LARGE:-1048576}"
huge="${GPU_BENCH_HUGE:-10000000}"

cargo build --release -p spherode
bin=target/release/spherode

echo "== 1. bench_32k: cpu and wgpu, wcsph, dfsph and iisph ($sizes, then $large)"
"$bin" bench sph --backend cpu,wgpu --pressure-solver wcsph,dfsph,iisph --neighbor-search sorted_grid \
  --particles "$sizes" --steps "$steps"
if [ "${GPU_BENCH_CPU_1M:-0}" = 1 ]; then
  "$bin" bench sph --backend cpu,wgpu --pressure-solver wcsph,dfsph,iisph --neighbor-search sorted_grid \
    --particles "$large" --steps "$steps"
else
  "$bin" bench sph --backend wgpu --pressure-solver wcsph,dfsph,iisph --particles "$large" --steps "$steps"
fi

echo "== 2. dam break at $large fluid particles, dfsph on the GPU"
"$bin" bench sph --pipeline pipelines/dam_break_splash.ron --backend wgpu --pressure-solver dfsph \
  --particles "$large" --steps "$steps"

echo "== 3. one step at $huge fluid particles on the GPU"
# A device too small for it refuses, naming the limit and how many particles fit.
if ! "$bin" bench sph --backend wgpu --pressure-solver wcsph --particles "$huge" --steps 1 --warmup 1; then
  echo "(refused by this device: see the line above)"
fi

echo "== 4. the erosion demo at full resolution, 0.5 s simulated, on the GPU"
demo="${GPU_BENCH_DEMO_SPACING:-0.00625}"
out="$(mktemp -d)"
"$bin" run pipelines/spot_erosion.ron --out "$out" --force -q --json \
  --set "scene.spacing=$demo" --set run.duration=0.5 --set 'sph.backend="wgpu"' \
  --set render=None --set export.ply=false
