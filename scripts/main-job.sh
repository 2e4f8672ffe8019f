#!/usr/bin/env bash
# The main job: the paper's study ("The Finer Points", Table I) on the built-in simulated
# datasets. Installs what is missing, builds only compare_extractors (Release) and runs it
# with no arguments: all 13 extractors with their paper presets over the testing sequences of
# sim-F1 and sim-F2, on every core, printing one table per firmware with the paper's figures
# beside ours and writing the report (md, csv, json, html and pictures) to out/study.
# An interrupted run resumes: finished units are kept in out/study/units.
# Extra arguments go to compare_extractors (e.g. --threads 1, --extractors kstrong,ca).
# Usage: bash scripts/main-job.sh [compare_extractors options]
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${RADAR_EXTRACT_JOBS:-$(nproc)}

bash scripts/install-deps.sh
mkdir -p build out
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DRADAR_EXTRACT_BUILD_TESTS=OFF \
  -DRADAR_EXTRACT_BUILD_BENCHMARKS=OFF > build/release-configure.log \
  || { cat build/release-configure.log; exit 1; }
cmake --build build/release -j "$jobs" --target compare_extractors
./build/release/examples/compare_extractors/compare_extractors "$@"
echo "main-job: report in out/study/report.html (and report.md, report.csv, report.json)"
