#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Radar odometry with K-strongest on a simulated sequence, then its KITTI errors.

    PYTHONPATH=build/gcc/python python3 examples/python/odometry_sim.py [--dataset sim-F2-short]
"""
import argparse
import sys
import time

import numpy as np

import radar_extract as rx


def frame_count(text):
    """--frames: a whole number >= 0 (argparse adds the option's name to the message)."""
    if not text.isdigit():
        raise argparse.ArgumentTypeError(f"'{text}' is not a whole number >= 0")
    return int(text)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dataset", default="sim-F2-short", help="one of rx.datasets()")
    parser.add_argument("--sequence", default="1", help="index or name within the dataset")
    parser.add_argument("--extractor", default="kstrong")
    parser.add_argument("--preset", default="paper-F2")
    parser.add_argument("--frames", type=frame_count, default=0,
                        help="0: the whole sequence (a whole number >= 0)")
    args = parser.parse_args()

    try:  # a bad dataset, sequence, extractor or preset: the message says which and why
        seq = rx.simulate(args.dataset, args.sequence, frames=args.frames)
        odo = rx.Odometry(args.extractor, preset=args.preset)
    except rx.InputError as e:
        sys.exit(f"{parser.prog}: {e}")
    truth = []
    start = time.perf_counter()
    for k, frame in enumerate(seq):
        result = odo.step(frame.scan)
        truth.append(frame.pose4)  # T_world_sensor at the scan time
        if (k + 1) % 20 == 0 or k + 1 == len(seq):
            print(f"[{k + 1:4d}/{len(seq)}] x {result.x:7.2f} m, y {result.y:7.2f} m, "
                  f"{1000 * (time.perf_counter() - start) / (k + 1):.1f} ms per scan "
                  f"(simulation included)", flush=True)

    _, estimate = odo.trajectory()
    errors = rx.kitti_errors(np.array(truth), estimate, step=4, frame_period_s=seq.period_s,
                             planar=True)
    if errors.empty:
        print("KITTI errors: the sequence is shorter than 100 m")
        return 1
    print(f"{seq.name}: {len(seq)} scans, {args.extractor} ({args.preset})")
    print(f"KITTI translational error: {errors.translation_percent:.3f} %")
    print(f"KITTI rotational error: {errors.rotation_deg_per_m:.5f} deg/m "
          f"over {len(errors.segments)} segments")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
