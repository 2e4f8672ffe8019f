#!/usr/bin/env python3
"""Summary table of the benchmark JSON files written by scripts/run-benchmarks.sh.

Median CPU time per benchmark; each fast path is divided by the reference measured in the same
run, and compared with its issue's targets (ms per scan, minimum speed-up, maximum ratio to CA).
Given several run folders (whole runs of all programs, one after another), every figure is the
median over the runs and the fast time's range over the runs is shown: on a shared VM the
machine's speed drifts over minutes, which one run cannot show.
A second table gives all 52 extractor rows (13 extractors x paper-F1/F2 x as coded/paper, from
all_rows.json) against issue 18's targets, with the instructions per scan that callgrind counted
for the rows in instructions.csv (written by scripts/run-benchmarks.sh when valgrind is there).
Usage: benchmark_summary.py RUN_FOLDER [RUN_FOLDER ...]
"""
import json
import os
import sys

# (label, file, fast benchmark, reference benchmark, ms target, min speed-up, max x CA)
ROWS = [
    ("CFAR CA", "cfar", "fast/ca", "plain/ca", 2.0, 10, None),
    ("CFAR CAGO", "cfar", "fast/cago", "plain/cago", 2.0, 10, None),
    ("CFAR CASO", "cfar", "fast/caso", "plain/caso", 2.0, 10, None),
    ("CFAR IS", "cfar", "fast/is", "plain/is", 2.0, 10, None),
    ("CFAR VI", "cfar", "fast/vi", "plain/vi", 2.0, 10, None),
    ("CFAR OS", "cfar", "fast/os", "plain/os", 2.0, 10, 2.0),
    ("CFAR TM", "cfar", "fast/tm", "plain/tm", 2.0, 10, 2.0),
    ("CFAR MSCA", "cfar", "fast/msca", "plain/msca", 2.0, 10, None),
    ("CFAR BFAR", "cfar", "fast/bfar", "plain/bfar", 2.0, 10, None),
    ("K-strongest", "extractors", "fast_kstrong", "reference_kstrong", 0.3, 5, None),
    ("Cen 2018", "extractors", "fast_cen2018", "reference_cen2018", 3.0, 5, None),
    ("Cen 2019", "extractors", "fast_cen2019", "reference_cen2019", 15.0, 5, None),
    ("CFEAR", "extractors", "fast_cfear", "reference_cfear", 2.0, 5, None),
    ("simulator, one 400x3360 scan (reference: the plain per-cell stage alone)", "sim", "bm_simulate_scan", "bm_reference_per_cell", 20.0,
     None, None),
    ("registration, ~1000 points", "odometry", "registration", None, 10.0, None, None),
    ("nearest neighbours (voxel vs brute force)", "odometry", "association_voxel",
     "association_brute_force", None, None, None),
]

UNIT_TO_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def medians(path):
    with open(path, encoding="utf-8") as f:
        data = json.load(f)
    result = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name", "median") != "median":
            continue
        name = b.get("run_name", b["name"]).removesuffix("_median")
        result[name] = b["cpu_time"] * UNIT_TO_MS[b.get("time_unit", "ns")]
    return result


def fmt_ms(ms):
    return f"{ms:.3g} ms" if ms >= 0.1 else f"{ms * 1e3:.3g} us"


def load_run(folder):
    runs = {}
    for row in ROWS:
        path = os.path.join(folder, row[1] + ".json")
        if row[1] not in runs:
            if not os.path.exists(path):
                sys.exit(f"{path}: missing; run scripts/run-benchmarks.sh")
            runs[row[1]] = medians(path)
    return runs


def median(values):
    v = sorted(values)
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def main(folders):
    runs = [load_run(f) for f in folders]
    with open(os.path.join(folders[0], "cfar.json"), encoding="utf-8") as f:
        context = json.load(f)["context"]
    print(f"Measured {context.get('date', '?')} on {context.get('host_name', '?')}, "
          f"{context.get('num_cpus', '?')} CPUs, load average {' '.join(f'{x:.2f}' for x in context.get('load_avg', []))}; "
          f"median CPU time of the repetitions, median over {len(runs)} run(s).\n")
    print("| component | fast (median CPU) | range over runs | reference, same run | speed-up | target | status |")
    print("|---|---|---|---|---|---|---|")
    for label, program, fast, ref, ms_target, min_speedup, max_ca in ROWS:
        times = [r[program].get(fast) for r in runs]
        if any(t is None for t in times):
            print(f"| {label} | missing benchmark `{fast}` | | | | | |")
            continue
        t = median(times)
        refs = [r[program].get(ref) for r in runs] if ref else []
        r = median(refs) if refs and all(refs) else None
        speedup = median([x / y for x, y in zip(refs, times)]) if r else None
        to_ca = median([y / run["cfar"]["fast/ca"] for y, run in zip(times, runs)])
        targets, ok = [], True
        if ms_target is not None:
            targets.append(f"< {ms_target:g} ms")
            ok &= t < ms_target
        if min_speedup is not None:
            targets.append(f">= {min_speedup}x")
            ok &= speedup is not None and speedup >= min_speedup
        if max_ca is not None:
            targets.append(f"<= {max_ca:g}x CA ({to_ca:.2f}x)")
            ok &= to_ca <= max_ca
        spread = f"{fmt_ms(min(times))} - {fmt_ms(max(times))}" if len(times) > 1 else "-"
        print(f"| {label} | {fmt_ms(t)} | {spread} | {fmt_ms(r) if r else '-'} | "
              f"{f'{speedup:.1f}x' if speedup else '-'} | {', '.join(targets) or '-'} | "
              f"{('met' if ok else 'not met') if targets else '-'} |")


# Issue 18's targets per extractor: ms per scan; OS and TM also within 1.5x of CA (same row).
ROW_TARGET_MS = {"ca": 0.6, "cago": 0.6, "caso": 0.6, "bfar": 0.6, "kstrong": 0.08,
                 "cen2019": 8.0}
RELATIVE_TO_CA = {"os": 1.5, "tm": 1.5}


def instructions(folder):
    path = os.path.join(folder, "instructions.csv")
    if not os.path.exists(path):
        return {}
    out = {}
    with open(path, encoding="utf-8") as f:
        next(f)
        for line in f:
            row, per_scan = line.strip().split(",")
            out[row] = float(per_scan)
    return out


def all_rows(folders):
    runs = []
    for folder in folders:
        path = os.path.join(folder, "all_rows.json")
        if os.path.exists(path):
            runs.append(medians(path))
    if not runs:
        return
    counted = instructions(folders[0])
    print(f"\nAll rows: median over {len(runs)} run(s), one Oxford scan per iteration over the 11 "
          "scans; plain = the reference port in the same run.\n")
    print("| extractor | preset | fidelity | fast (median CPU) | plain, same run | speed-up | "
          "instructions per scan | target | status |")
    print("|---|---|---|---|---|---|---|---|---|")
    rows = sorted({k.split("/", 1)[1] for k in runs[0] if k.startswith("fast/")},
                  key=lambda r: list(runs[0]).index("fast/" + r))
    for row in rows:
        name, preset, mode = row.split("/")
        t = median([r["fast/" + row] for r in runs])
        refs = [r.get("plain/" + row) for r in runs]
        plain = median(refs) if all(refs) else None
        limit = ROW_TARGET_MS.get(name, 2.0)
        target, ok = f"< {limit:g} ms", t < limit
        if name in RELATIVE_TO_CA:
            ca = median([r[f"fast/ca/{preset}/{mode}"] for r in runs])
            target += f", <= {RELATIVE_TO_CA[name]:g}x CA ({t / ca:.2f}x)"
            ok &= t / ca <= RELATIVE_TO_CA[name]
        instr = counted.get(row)
        print(f"| {name} | {preset} | {mode} | {fmt_ms(t)} | {fmt_ms(plain) if plain else '-'} | "
              f"{f'{plain / t:.1f}x' if plain else '-'} | "
              f"{f'{instr / 1e6:.1f} M' if instr else '-'} | {target} | "
              f"{'met' if ok else 'not met'} |")


if __name__ == "__main__":
    folders = sys.argv[1:] or ["out/benchmarks"]
    main(folders)
    all_rows(folders)
