#!/usr/bin/env bash
# The main job on its embedded default: installs what is missing, builds the programs
# (Release) and runs continuous-time ICP odometry with K-strongest over the built-in
# simulated dataset sim-F2, printing the KITTI errors against the simulator's ground truth.
# Extra arguments are passed to the odometry program (e.g. --extractor cfear).
# Usage: bash scripts/main-job.sh [odometry options]
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${RADAR_EXTRACT_JOBS:-$(nproc)}

bash scripts/install-deps.sh
mkdir -p build out
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DRADAR_EXTRACT_BUILD_TESTS=OFF \
  -DRADAR_EXTRACT_BUILD_BENCHMARKS=OFF > build/release-configure.log \
  || { cat build/release-configure.log; exit 1; }
cmake --build build/release -j "$jobs" --target odometry
./build/release/examples/odometry/odometry --dataset sim-F2 --extractor kstrong --preset paper-F2 \
  --out out/sim-F2_kstrong.tum --format tum --plot out/sim-F2_kstrong.svg "$@"
echo "main-job: trajectory in out/sim-F2_kstrong.tum, plot in out/sim-F2_kstrong.svg"
