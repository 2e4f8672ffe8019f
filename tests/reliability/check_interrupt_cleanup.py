#!/usr/bin/env python3
"""A program stopped by SIGTERM (a scheduler's time limit) or SIGINT (Ctrl-C) while it writes
leaves no staged output behind and ends by that signal (io/interrupt_cleanup.hpp).

extract (a staged CSV) gets SIGTERM once its staged file holds bytes; simulate (a staging
folder of scans) gets SIGINT once a scan is in the staging folder. Every wait is bounded.
Usage: check_interrupt_cleanup.py --extract EXE --simulate EXE --work SCRATCH_DIR
"""
import argparse
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path


def fail(message):
    print(f"FAIL: {message}")
    sys.exit(1)


def wait_until(proc, ready, seconds=20.0):
    """Polls `ready()` until it holds; fails if the program ends first or time runs out."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if ready():
            return
        if proc.poll() is not None:
            fail(f"{proc.args[0]} ended (exit {proc.returncode}) before it began writing")
        time.sleep(0.02)
    proc.kill()
    proc.wait()
    fail(f"{proc.args[0]} did not begin writing within {seconds:.0f} s")


def stop_and_check(proc, sig, work, what):
    proc.send_signal(sig)
    try:
        code = proc.wait(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        fail(f"{what}: did not end within 20 s of {sig.name}")
    if code != -sig:
        fail(f"{what}: exit status {code}, expected death by {sig.name} ({-sig})")
    left = [str(p.relative_to(work)) for p in work.rglob("*")]
    if left:
        fail(f"{what}: {sig.name} left {left[:5]}")
    print(f"ok: {what}: ended by {sig.name}, nothing left in {work}")


def staged(work, part):
    return [p for p in work.rglob("*") if part in p.name]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--extract", required=True)
    ap.add_argument("--simulate", required=True)
    ap.add_argument("--work", required=True, type=Path)
    args = ap.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)

    # extract: the whole sim-F2 testing sequence takes far longer than the wait below.
    work = args.work / "extract"
    work.mkdir(parents=True)
    proc = subprocess.Popen([args.extract, "--extractor", "kstrong",
                             "--threads", "1", "--out", str(work / "points.csv"), "sim-F2"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    wait_until(proc, lambda: any(p.stat().st_size > 0 for p in staged(work, ".partial-")))
    stop_and_check(proc, signal.SIGTERM, work, "extract")

    # simulate: a staging folder (.simulate.partial-PID) with scans in it.
    work = args.work / "simulate"
    work.mkdir(parents=True)
    proc = subprocess.Popen([args.simulate, "--dataset", "sim-F2",
                             "--quiet", "--out", str(work)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    wait_until(proc, lambda: any(p.suffix == ".png" for p in staged(work, "")))
    stop_and_check(proc, signal.SIGINT, work, "simulate")
    print("PASS: interrupted programs leave no staged output")


if __name__ == "__main__":
    main()
