#!/usr/bin/env python3
"""A program stopped by SIGTERM (a scheduler's time limit) or SIGINT (Ctrl-C) while it writes
leaves no staged output behind and ends by that signal (io/interrupt_cleanup.hpp).

extract (a staged CSV) gets SIGTERM once its staged file holds bytes; simulate (a staging
folder of scans) gets SIGINT once a scan is in the staging folder. Every wait is bounded.
simulate replacing an earlier sequence gets SIGTERM right after the first rename of its publish
(the earlier sequence moved aside) and right after the second (the new one in place), raised by
the LD_PRELOAD shim raise_after_rename.cpp: either way the new sequence must be in place and
nothing else left. If both the second rename and its undo fail (the shim fails every rename onto
the sequence's name), simulate must report where the earlier sequence is kept, and keep it whole.
Programs with several outputs publish them together: extract (CSV and --image), odometry
(trajectory and --plot) and evaluate (--plot and --trajectory-plot) get SIGTERM right after the
rename of their first output; each must end by it with every output new, none left old.
Usage: check_interrupt_cleanup.py --extract EXE --simulate EXE --raise-after-rename SHIM.so
       --work SCRATCH_DIR [--odometry EXE] [--evaluate EXE]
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
    ap.add_argument("--raise-after-rename", required=True, type=Path)
    ap.add_argument("--work", required=True, type=Path)
    ap.add_argument("--odometry")
    ap.add_argument("--evaluate")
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

    for window, variable in (("between its renames", "RADAR_EXTRACT_RAISE_AFTER_RENAME_FROM"),
                             ("after its renames", "RADAR_EXTRACT_RAISE_AFTER_RENAME_TO")):
        check_publish(args, window, variable)
    check_failed_undo(args)
    check_outputs_published_together(args)
    print("PASS: interrupted programs leave no staged output")


def simulate_short(args, work, frames, env=None):
    return subprocess.run([args.simulate, "--dataset", "sim-F2-short", "--frames", str(frames),
                           "--quiet", "--out", str(work)],
                          env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                          timeout=60)


def check_publish(args, window, variable):
    """An earlier 3-scan sequence replaced by a 2-scan one; SIGTERM at `window`."""
    what = f"simulate, SIGTERM {window}"
    work = args.work / ("publish_" + variable.rsplit("_", 1)[1].lower())
    work.mkdir(parents=True)
    done = simulate_short(args, work, 3)
    if done.returncode != 0:
        fail(f"simulate: {done.stderr.decode()}")
    (root,) = list(work.iterdir())
    env = dict(os.environ, LD_PRELOAD=str(args.raise_after_rename), **{variable: str(root)})
    done = simulate_short(args, work, 2, env)
    if done.returncode != -signal.SIGTERM:
        fail(f"{what}: exit status {done.returncode}, expected death by SIGTERM: "
             f"{done.stderr.decode()}")
    left = sorted(str(p.relative_to(work)) for p in work.rglob("*"))
    scans = sorted(p.name for p in (root / "radar").glob("*.png"))
    expected = sorted([root.name, f"{root.name}/radar", f"{root.name}/applanix",
                       f"{root.name}/applanix/radar_poses.csv"] +
                      [f"{root.name}/radar/{name}" for name in scans])
    if len(scans) != 2 or left != expected:
        fail(f"{what}: expected the new 2-scan sequence alone, found {left}")
    poses = (root / "applanix" / "radar_poses.csv").read_text().splitlines()
    if len(poses) != 3:
        fail(f"{what}: radar_poses.csv has {len(poses)} lines, expected a header and 2 rows")
    print(f"ok: {what}: the new sequence is in place, nothing else left")


def check_failed_undo(args):
    """An earlier 3-scan sequence; its replacement and the rename back onto its name both fail."""
    what = "simulate, publish and undo both failing"
    work = args.work / "publish_failed_undo"
    work.mkdir(parents=True)
    done = simulate_short(args, work, 3)
    if done.returncode != 0:
        fail(f"simulate: {done.stderr.decode()}")
    (root,) = list(work.iterdir())
    env = dict(os.environ, LD_PRELOAD=str(args.raise_after_rename),
               RADAR_EXTRACT_FAIL_RENAME_TO=str(root))
    done = simulate_short(args, work, 2, env)
    message = done.stderr.decode()
    if done.returncode <= 0 or "is kept at" not in message:
        fail(f"{what}: exit status {done.returncode}, expected an error saying where the earlier "
             f"sequence is kept: {message}")
    kept = [p for p in work.glob(".simulate.partial-*/." + root.name + ".replaced")]
    if root.exists() or len(kept) != 1 or str(kept[0]) not in message:
        fail(f"{what}: expected the earlier sequence at the path named in {message!r}, found "
             f"{sorted(str(p.relative_to(work)) for p in work.rglob('*'))[:8]}")
    scans = list((kept[0] / "radar").glob("*.png"))
    poses = (kept[0] / "applanix" / "radar_poses.csv").read_text().splitlines()
    if len(scans) != 3 or len(poses) != 4:
        fail(f"{what}: the kept earlier sequence has {len(scans)} scans and {len(poses)} pose "
             "lines, expected 3 and a header with 3 rows")
    print(f"ok: {what}: the earlier sequence is kept whole where the error says")


def signalled_after_first_rename(args, what, work, command, outputs):
    """Runs `command` with earlier `outputs` in place and SIGTERM right after the rename onto
    the first one; every output must then be new (not the earlier text) and nothing left."""
    for out in outputs:
        out.write_text("earlier\n")
    env = dict(os.environ, LD_PRELOAD=str(args.raise_after_rename),
               RADAR_EXTRACT_RAISE_AFTER_RENAME_TO=str(outputs[0]))
    done = subprocess.run(command, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                          timeout=60)
    if done.returncode != -signal.SIGTERM:
        fail(f"{what}: exit status {done.returncode}, expected death by SIGTERM: "
             f"{done.stderr.decode()}")
    old = [o.name for o in outputs if o.read_bytes() == b"earlier\n"]
    if old:
        fail(f"{what}: SIGTERM after the first output's rename left {old} old beside "
             f"{sorted(o.name for o in outputs if o.name not in old)} new")
    left = sorted(p.name for p in work.iterdir() if ".partial" in p.name)
    if left:
        fail(f"{what}: SIGTERM left {left}")
    print(f"ok: {what}: SIGTERM after the first rename, every output new, nothing left")


def check_outputs_published_together(args):
    work = args.work / "together"
    work.mkdir(parents=True)
    done = simulate_short(args, work / "seq", 1)
    if done.returncode != 0:
        fail(f"simulate: {done.stderr.decode()}")
    (scan,) = list((work / "seq").glob("*/radar/*.png"))
    signalled_after_first_rename(
        args, "extract --out --image", work,
        [args.extract, "--extractor", "kstrong", "--out", str(work / "points.csv"), "--image",
         str(work / "overlay.png"), str(scan)], [work / "points.csv", work / "overlay.png"])
    if args.odometry:
        signalled_after_first_rename(
            args, "odometry --out --plot", work,
            [args.odometry, "--dataset", "sim-F2-short", "--extractor", "kstrong", "--preset",
             "paper-F2", "--param", "sim.max_frames=3", "--quiet", "--out",
             str(work / "trajectory.tum"), "--plot", str(work / "trajectory.svg")],
            [work / "trajectory.tum", work / "trajectory.svg"])
    if args.evaluate:
        with open(work / "gt.tum", "w") as gt:
            for i in range(201):
                gt.write(f"{1000 + 0.25 * i:.6f} {float(i):.6f} 0 0 0 0 0 1\n")
        signalled_after_first_rename(
            args, "evaluate --plot --trajectory-plot", work,
            [args.evaluate, "--format", "tum", "--gt", str(work / "gt.tum"), "--est",
             str(work / "gt.tum"), "--plot", str(work / "errors.svg"), "--trajectory-plot",
             str(work / "path.svg")], [work / "errors.svg", work / "path.svg"])


if __name__ == "__main__":
    main()
