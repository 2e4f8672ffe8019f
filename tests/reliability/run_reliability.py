#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Runs the reliability cases (cases.py) against the built programs.

    run_reliability.py --bin BUILD/examples [--data DIR] [--program NAME] [--table FILE.md]

Each case runs one program with careless or hostile arguments and gets one verdict:
  ok       the expected exit code and message, every watched file byte-identical
  crash    killed by a signal, std::terminate, or a sanitizer report
  hang     still running at the case's time limit
  lost     a watched input or earlier output changed, or a half-written output was left
  silent   exit code 0 where an error was due (or a wrong result passed as right)
  unclear  refused, but the message does not say what and why (or not as `program: ...`)
  refused  a valid invocation failed
Exits non-zero unless every case is ok. Fixtures (scans, trajectories, scenes) are made in a
scratch folder: the shared data is copied there, never written.
"""
import argparse
import hashlib
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases as case_table  # noqa: E402

VERDICTS = ["ok", "crash", "hang", "lost", "silent", "unclear", "refused"]


def png_grey(path, width, height, rows, depth=8, colour_type=0):
    """A minimal PNG (rows: list of bytes objects, filter 0); 8-bit grey unless told (a palette
    PNG, colour type 3, gets a grey palette)."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(
            ">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + r for r in rows)
    palette = chunk(b"PLTE", bytes(i // 3 for i in range(768))) if colour_type == 3 else b""
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n"
                + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, depth, colour_type, 0, 0, 0))
                + palette + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def kitti_line(x, z, yaw=0.0):
    import math
    c, s = math.cos(yaw), math.sin(yaw)
    # camera frame: y down, motion in x-z
    return f"{c:.9f} 0 {s:.9f} {x:.6f} 0 1 0 0 {-s:.9f} 0 {c:.9f} {z:.6f}\n"


def make_fixtures(root, bins, data, name="fixtures"):
    """Builds every input the cases name; returns the placeholder map."""
    fx = os.path.join(root, name)
    os.makedirs(fx)
    p = {"FX": fx}
    # A synthetic Oxford-layout scan with a ring at 20 m (the extract test tool's).
    p["RING"] = os.path.join(fx, "ring.png")
    subprocess.run([os.path.join(bins, "extract", "extract_test_tool"), "make", p["RING"]],
                   check=True, stdout=subprocess.DEVNULL)
    # Corrupt scans: truncated, not a PNG, empty, a colour-less tiny PNG of the wrong layout.
    ring = open(p["RING"], "rb").read()
    p["TRUNC"] = os.path.join(fx, "truncated.png")
    open(p["TRUNC"], "wb").write(ring[: len(ring) // 2])
    p["TEXTPNG"] = os.path.join(fx, "text.png")
    open(p["TEXTPNG"], "w").write("this is not a png\n")
    p["EMPTY"] = os.path.join(fx, "empty.png")
    open(p["EMPTY"], "wb").close()
    p["TINY"] = os.path.join(fx, "tiny.png")
    png_grey(p["TINY"], 4, 3, [bytes([1, 2, 3, 4])] * 3)
    # Scans of an Oxford scan's size (3779 x 400) in the wrong layout, and one 4000 wide (3989
    # bins: no known layout).
    for key, width, depth, colour_type, channels in [("G16", 3779, 16, 0, 2), ("RGB", 3779, 8, 2, 3),
                                                     ("PALETTE", 3779, 8, 3, 1),
                                                     ("WIDE", 4000, 8, 0, 1)]:
        p[key] = os.path.join(fx, key.lower() + ".png")
        png_grey(p[key], width, 400, [bytes(width * channels)] * 400, depth, colour_type)
    # A folder of good scans with a corrupt one in the middle.
    p["BADSEQ"] = os.path.join(fx, "badseq")
    os.makedirs(p["BADSEQ"])
    for k in range(5):
        shutil.copy(p["RING"], os.path.join(p["BADSEQ"], f"{k}.png"))
    shutil.copy(p["TRUNC"], os.path.join(p["BADSEQ"], "5.png"))
    # An Oxford-layout sequence of 4 ring scans whose third has INT64_MAX as its last row time
    # (increasing, so the reader passes it on to the odometry).
    p["TIMESEQ"] = os.path.join(fx, "timeseq")
    os.makedirs(os.path.join(p["TIMESEQ"], "radar"))
    with open(os.path.join(p["TIMESEQ"], "radar.timestamps"), "w") as ts:
        for k in range(4):
            t = 1547131046353776 + 250000 * k
            extra = ["399", str(2**63 - 1)] if k == 2 else []
            scan = os.path.join(p["TIMESEQ"], "radar", f"{t}.png")
            subprocess.run([os.path.join(bins, "extract", "extract_test_tool"), "make", scan,
                            str(t)] + extra, check=True, stdout=subprocess.DEVNULL)
            ts.write(f"{t} 1\n")
            if k == 2:
                p["TIMESCAN"] = scan
    p["EMPTYDIR"] = os.path.join(fx, "emptydir")
    os.makedirs(p["EMPTYDIR"])
    # Trajectories: a 600 m straight drive at 1 m per pose; the estimate 2 % long, which is a
    # KITTI t_err/L of exactly 0.02 on every segment.
    gt_k, est_k = os.path.join(fx, "gt.txt"), os.path.join(fx, "est.txt")
    with open(gt_k, "w") as g, open(est_k, "w") as e:
        for i in range(601):
            g.write(kitti_line(0.0, float(i)))
            e.write(kitti_line(0.0, 1.02 * i))
    p["GT_K"], p["EST_K"] = gt_k, est_k
    gt_t, est_t = os.path.join(fx, "gt.tum"), os.path.join(fx, "est.tum")
    with open(gt_t, "w") as g, open(est_t, "w") as e:
        for i in range(601):
            t = 1000.0 + 0.25 * i
            g.write(f"{t:.6f} {float(i):.6f} 0 0 0 0 0 1\n")
            e.write(f"{t:.6f} {1.02 * i:.6f} 0 0 0 0 0 1\n")
    p["GT_T"], p["EST_T"] = gt_t, est_t
    dup = os.path.join(fx, "gt_repeat.tum")
    lines = open(gt_t).read().splitlines(True)
    open(dup, "w").write("".join(lines[:10] + [lines[9]] + lines[10:]))
    p["GT_DUP"] = dup
    p["GT_SHORT"] = os.path.join(fx, "short.txt")
    open(p["GT_SHORT"], "w").write("".join(kitti_line(0.0, float(i)) for i in range(20)))
    p["GT_NAN"] = os.path.join(fx, "nan.txt")
    open(p["GT_NAN"], "w").write(kitti_line(0.0, 0.0) + kitti_line(0.0, 1.0).replace("1.000000", "nan"))
    p["GT_BADROT"] = os.path.join(fx, "badrot.txt")
    open(p["GT_BADROT"], "w").write("2 0 0 0 0 1 0 0 0 0 1 0\n")
    # Scenes for simulate --scene.
    scenes = {
        "SCENE": '{"walls": [{"a": [-20, 15], "b": [60, 15]}], "drive": {"segments": '
                 '[{"duration_s": 1.0, "forward_mps": 5}]}}',
        "SCENE_NEGCOUNT": '{"clusters": [{"centre": [10, 10], "count": -1}], "drive": '
                          '{"segments": [{"duration_s": 1, "forward_mps": 5}]}}',
        "SCENE_HUGECOUNT": '{"clusters": [{"centre": [10, 10], "count": 4000000000}], "drive": '
                           '{"segments": [{"duration_s": 1, "forward_mps": 5}]}}',
        "SCENE_LONG": '{"drive": {"segments": [{"duration_s": 1e12, "forward_mps": 5}]}}',
        "SCENE_NODRIVE": '{"walls": []}',
        "SCENE_BADJSON": '{"walls": [',
        "SCENE_BADVEC": '{"walls": [{"a": [1], "b": [2, 3]}], "drive": {"segments": '
                        '[{"duration_s": 1}]}}',
        "SCENE_ZERODUR": '{"drive": {"segments": [{"duration_s": 0}]}}',
        "SCENE_NANDUR": '{"drive": {"segments": [{"duration_s": "x"}]}}',
        "SCENE_BADSTART": '{"drive": {"start": [0, 0], "segments": [{"duration_s": 1}]}}',
        "SCENE_NOTOBJ": '[1, 2, 3]',
        "SCENE_EARLY_F2": '{"drive": {"start_us": 1620000000000000, "segments": '
                          '[{"duration_s": 1, "forward_mps": 5}]}}',
        "SCENE_NEGRADIUS": '{"poles": [{"centre": [5, 5], "radius_m": -1}], "drive": '
                           '{"segments": [{"duration_s": 1, "forward_mps": 5}]}}',
    }
    for key, text in scenes.items():
        p[key] = os.path.join(fx, key.lower() + ".json")
        open(p[key], "w").write(text)
    # Real Oxford scans, copied (the cases may try to overwrite them).
    ox = os.path.join(data, "oxford_tiny") if data else ""
    if ox and os.path.isdir(os.path.join(ox, "radar")):
        p["OX"] = os.path.join(fx, "oxford_tiny")
        shutil.copytree(ox, p["OX"])
        scans = sorted(os.listdir(os.path.join(p["OX"], "radar")))
        p["S0"] = os.path.join(p["OX"], "radar", scans[0])
        p["OXGT"] = os.path.join(p["OX"], "gt", "radar_odometry.csv")
        p["OXTS"] = os.path.join(p["OX"], "radar.timestamps")
        rad = os.path.join(data, "radiate_tiny")
        if os.path.isfile(os.path.join(rad, "Navtech_Polar.txt")):
            p["RAD"] = os.path.join(fx, "radiate_tiny")
            shutil.copytree(rad, p["RAD"])
        p["OXBAD"] = os.path.join(fx, "oxford_bad")
        shutil.copytree(ox, p["OXBAD"])
        sixth = os.path.join(p["OXBAD"], "radar", scans[5])
        data6 = open(sixth, "rb").read()
        open(sixth, "wb").write(data6[: len(data6) // 3])
    return p


def stat_snapshot(top):
    """(size, mtime) of every file under a folder: any write changes it, cheaply."""
    out = {}
    for d, dirs, files in os.walk(top):
        for f in files + dirs:
            st = os.lstat(os.path.join(d, f))
            out[os.path.join(d, f)] = (st.st_size, st.st_mtime_ns, st.st_mode)
    return out


def snapshot(paths):
    """sha256 of every file under each path (folders recursively)."""
    out = {}
    for top in paths:
        if os.path.isdir(top):
            for d, _, files in os.walk(top):
                for f in files:
                    full = os.path.join(d, f)
                    out[full] = hashlib.sha256(open(full, "rb").read()).hexdigest()
        elif os.path.isfile(top):
            out[top] = hashlib.sha256(open(top, "rb").read()).hexdigest()
        else:
            out[top] = None
    return out


def expand(text, p):
    return re.sub(r"\{([A-Z0-9_]+)\}", lambda m: p[m.group(1)], text)


def run_case(c, bins, p, root):
    cdir = os.path.join(root, "case", c.id)
    os.makedirs(cdir)
    q = dict(p, C=cdir)
    for src, dst in c.setup:
        dst = expand(dst, q)
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        if src.startswith("text:"):
            open(dst, "w").write(src[5:])
        else:
            shutil.copy(expand("{" + src + "}", q), dst)
    watch = [expand(w, q) for w in c.watch]
    # Every fixture is watched: nothing may write into the inputs.
    before = snapshot(watch)
    before.update(stat_snapshot(p["FX"]))
    exe = os.path.join(bins, c.program, c.program)
    for pre in c.pre:  # an earlier run whose output the case then replaces
        subprocess.run([exe] + [expand(a, q) for a in pre], cwd=cdir, capture_output=True,
                       timeout=c.timeout, check=True)
    args = [expand(a, q) for a in c.args]
    start = time.monotonic()
    try:
        r = subprocess.run([exe] + args, cwd=cdir, capture_output=True, timeout=c.timeout,
                           stdin=subprocess.DEVNULL)
        rc, out, err = r.returncode, r.stdout.decode(errors="replace"), r.stderr.decode(errors="replace")
    except subprocess.TimeoutExpired as e:
        return "hang", f"still running after {c.timeout} s", time.monotonic() - start, ""
    seconds = time.monotonic() - start
    text = out + err
    if rc < 0 or rc in (134, 136, 139) or re.search(
            r"terminate called|AddressSanitizer|LeakSanitizer|runtime error:|Segmentation fault", err):
        return "crash", f"rc {rc}: {err.strip()[-300:]}", seconds, err
    after = snapshot(watch)
    after.update(stat_snapshot(p["FX"]))
    changed = [k for k in set(before) | set(after) if before.get(k) != after.get(k)]
    if changed:
        return "lost", "changed: " + ", ".join(sorted(os.path.relpath(k, root) for k in changed)[:4]), seconds, err
    for a in c.absent:
        a = expand(a, q)
        if os.path.exists(a):
            return "lost", f"left {os.path.relpath(a, root)} behind", seconds, err
    # Staged temporaries never outlive a run.
    leftovers = [f for f in os.listdir(cdir) if ".partial-" in f]
    if leftovers:
        return "lost", f"left temporary {leftovers[0]}", seconds, err
    if c.rc == 0:
        if rc != 0:
            return "refused", f"rc {rc}: {err.strip()[-300:]}", seconds, err
    elif rc == 0:
        return "silent", f"rc 0: {out.strip()[-200:]}", seconds, err
    elif isinstance(c.rc, int) and c.rc > 0 and rc != c.rc:
        return "unclear", f"rc {rc}, expected {c.rc}: {err.strip()[-200:]}", seconds, err
    if c.msg and not re.search(c.msg, text):
        return ("unclear" if c.rc != 0 else "silent"), f"message /{c.msg}/ not in: {text.strip()[-300:]}", seconds, err
    if c.rc != 0 and c.prefix and not re.search(r"(^|\n)" + re.escape(c.program) + r": ", err):
        return "unclear", f"error not reported as '{c.program}: ...': {err.strip()[-200:]}", seconds, err
    for f in c.present:
        if not os.path.isfile(expand(f, q)):
            return "silent", f"missing output {f}", seconds, err
    for f, pattern in c.contains:
        f = expand(f, q)
        if not os.path.isfile(f) or not re.search(pattern, open(f, errors="replace").read()):
            return "silent", f"{f} lacks /{pattern}/", seconds, err
    return "ok", "", seconds, err


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True, help="the build's examples/ folder")
    ap.add_argument("--data", default=os.environ.get("RADAR_EXTRACT_DATA", ""))
    ap.add_argument("--program", default="", help="only this program's cases")
    ap.add_argument("--table", default="", help="write the verdict table (markdown) here")
    ap.add_argument("--keep", action="store_true", help="keep the scratch folder")
    ap.add_argument("--pending", action="store_true",
                    help="also run the cases another layer has still to fix (never fail on them)")
    a = ap.parse_args()
    a.data = os.environ.get("RADAR_EXTRACT_DATA") or a.data
    a.bin = os.path.abspath(a.bin)
    selected = [c for c in case_table.CASES if (not a.program or c.program == a.program)
                and (a.pending or not c.pending)]
    root = tempfile.mkdtemp(prefix="radar_extract_reliability_")
    try:
        p = make_fixtures(root, a.bin, a.data)
        counts = {v: 0 for v in VERDICTS}
        rows, skipped, failed = [], 0, 0
        t0 = time.monotonic()
        for c in selected:
            if any("{" + k + "}" in " ".join(c.args + c.watch) and k not in p
                   for k in ("OX", "S0", "OXBAD", "OXGT", "OXTS", "RAD")):
                skipped += 1
                continue
            verdict, why, seconds, _ = run_case(c, a.bin, p, root)
            if verdict == "lost":  # a damaged fixture must not decide the next cases
                shutil.rmtree(p["FX"], ignore_errors=True)
                p = make_fixtures(root, a.bin, a.data, f"fixtures-{len(rows)}")
            counts[verdict] += 1
            rows.append((c, verdict, why, seconds))
            if verdict != "ok" and c.pending:
                print(f"PENDING {c.id} [{verdict}] ({c.pending})\n     {why}")
            elif verdict != "ok":
                failed += 1
                print(f"FAIL {c.id} [{verdict}] {c.program} {' '.join(c.args)}\n     {why}")
        total = time.monotonic() - t0
        summary = ", ".join(f"{v} {counts[v]}" for v in VERDICTS)
        print(f"{len(rows)} cases in {total:.1f} s: {summary}" +
              (f"; {skipped} skipped (SKIPPED: no shared data at '{a.data}')" if skipped else ""))
        if a.table:
            with open(a.table, "w") as t:
                t.write("| case | program | arguments | before | verdict | s |\n|---|---|---|---|---|---|\n")
                for c, v, why, s in rows:
                    args = " ".join(c.args).replace("|", "\\|")
                    v = v + (" (pending: " + c.pending + ")" if c.pending and v != "ok" else "")
                    t.write(f"| {c.id} | {c.program} | `{args}` | {c.before} | {v} | {s:.2f} |\n")
        return 1 if failed else 0
    finally:
        if a.keep:
            print("scratch kept in", root)
        else:
            shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
