#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Benchmark: extract() from Python against the same C++ call, side by side in one run.

For each extractor, rounds alternate between
  C++     make_extractor(name, preset) + extract, timed in C++ (radar_extract._benchmark),
  Python  radar_extract.extract(scan, name, preset=...), timed per call with perf_counter
          (argument conversion, GIL release, the numpy result and its deallocation included),
and the same pair with one extractor made beforehand (C++ any_extractor::extract vs
Python Extractor.extract). The table gives each mode's median time per call and the ratio
Python / C++ of the medians.

    PYTHONPATH=build/gcc/python python3 tests/python/bench_extract.py [--check 5]
"""
import argparse
import os
import pathlib
import statistics
import sys
import time

import radar_extract as rx

DEFAULT = ["kstrong", "ca", "os", "bfar", "cfear", "cen2018"]
NOT_CFAR = {"kstrong", "cen2018", "cen2019", "cfear"}


def preset_of(name, preset):
    """"auto": the presets of docs/performance.md (CFAR with F2, the others with F1)."""
    if preset != "auto":
        return preset
    return "paper-F1" if name in NOT_CFAR else "paper-F2"


def oxford_scan(path):
    if path:
        return rx.read_navtech_png(path), path
    data = os.environ.get("RADAR_EXTRACT_DATA") or os.environ.get("RADAR_EXTRACT_DEFAULT_DATA") \
        or pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "data"
    path = pathlib.Path(data) / "oxford_tiny" / "radar" / "1547131046353776.png"
    if path.exists():
        return rx.read_navtech_png(path), str(path)
    print(f"{path} not found: timing a simulated Oxford-like scan instead", file=sys.stderr)
    return rx.simulate("sim-oxford", 0, frames=1)[0].scan, "sim-oxford scan 0"


def python_seconds(call, repeats):
    out = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        out.append(time.perf_counter() - start)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scan", help="a Navtech polar PNG (default: the first Oxford scan)")
    parser.add_argument("--extractors", default=",".join(DEFAULT), help="names, or 'all'")
    parser.add_argument("--preset", default="auto", help="auto: CFAR paper-F2, others paper-F1")
    parser.add_argument("--repeats", type=int, default=40, help="calls per mode and round")
    parser.add_argument("--rounds", type=int, default=5, help="alternating rounds")
    parser.add_argument("--check", type=float, help="fail if Python costs more than this %% extra")
    args = parser.parse_args()
    names = list(rx.extractors()) if args.extractors == "all" else args.extractors.split(",")
    scan, source = oxford_scan(args.scan)
    print(f"scan: {source}; preset {args.preset}; {args.rounds} rounds x {args.repeats} calls "
          f"per mode, medians per call")
    print("\n| extractor | points | C++ extract [ms] | Python extract [ms] | ratio "
          "| C++ prebuilt [ms] | Python Extractor [ms] | ratio |")
    print("|---|---|---|---|---|---|---|---|")
    worst = 0.0
    for name in names:
        preset = preset_of(name, args.preset)
        extractor = rx.Extractor(name, preset=preset)
        expected = len(rx.extract(scan, name, preset=preset))
        times = {"cpp": [], "py": [], "cpp_pre": [], "py_pre": []}
        for _ in range(args.rounds):
            seconds, points = rx._benchmark.cpp_extract_seconds(scan, name, preset, args.repeats,
                                                                 True)
            assert points == expected * args.repeats, (name, points, expected)
            times["cpp"] += seconds.tolist()
            times["py"] += python_seconds(lambda: rx.extract(scan, name, preset=preset),
                                          args.repeats)
            seconds, _ = rx._benchmark.cpp_extract_seconds(scan, name, preset, args.repeats, False)
            times["cpp_pre"] += seconds.tolist()
            times["py_pre"] += python_seconds(lambda: extractor.extract(scan), args.repeats)
        med = {k: 1000.0 * statistics.median(v) for k, v in times.items()}
        ratio, ratio_pre = med["py"] / med["cpp"], med["py_pre"] / med["cpp_pre"]
        worst = max(worst, ratio, ratio_pre)
        print(f"| {name} ({preset}) | {expected} | {med['cpp']:.3f} | {med['py']:.3f} | {ratio:.3f} "
              f"| {med['cpp_pre']:.3f} | {med['py_pre']:.3f} | {ratio_pre:.3f} |", flush=True)
    print(f"\nworst ratio Python / C++: {worst:.3f}")
    if args.check is not None and worst > 1.0 + args.check / 100.0:
        print(f"FAILED: Python costs {100 * (worst - 1):.1f} % more than C++ "
              f"(limit {args.check} %)")
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
