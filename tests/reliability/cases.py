# SPDX-License-Identifier: BSD-3-Clause
"""The reliability case table: careless and hostile invocations of the seven programs.

Placeholders: {C} the case's own scratch folder (the working directory), {RING} a synthetic
Oxford-layout scan, {TRUNC}/{TEXTPNG}/{EMPTY}/{TINY} corrupt scans, {BADSEQ} five good scans
and a truncated sixth, {GT_K}/{EST_K} KITTI trajectories (estimate 2 % long), {GT_T}/{EST_T}
the same as TUM, {GT_DUP} TUM with a repeated time at line 11, {SCENE...} simulator scenes,
{OX} a copy of ../shared/data/oxford_tiny, {S0} its first scan, {OXBAD} a copy whose sixth
scan is truncated, {OXGT}/{OXTS} its ground truth and radar.timestamps (cases using these are
skipped without the shared data).

`before` is the verdict of the issue's probe (#16) for the cases it lists, "" for new ones.
`rc`: 0 must succeed, "fail" any non-zero code, N exactly N. `msg`: a regex the output must
contain. `watch`: files that must be byte-identical afterwards (every fixture always is).
`absent`/`present`: files that must not / must exist afterwards. `setup`: (source, target)
copies into {C} made first ("text:..." writes that text). `pre`: argument lists of the same
program run first (to leave an earlier output behind).
"""


def re_escape(text):
    import re
    return re.escape(text)


class Case:
    def __init__(self, id, program, args, rc="fail", msg="", before="", watch=(), setup=(),
                 absent=(), present=(), contains=(), timeout=30, prefix=True, pre=(),
                 pending=""):
        self.id, self.program, self.args = id, program, list(args)
        self.rc, self.msg, self.before = rc, msg, before
        self.watch, self.setup = list(watch), list(setup)
        self.absent, self.present, self.contains = list(absent), list(present), list(contains)
        self.timeout, self.prefix, self.pre = timeout, prefix, [list(p) for p in pre]
        self.pending = pending  # why it is not fixed yet (run with --pending)


CASES = []


def add(*a, **k):
    c = Case(*a, **k)
    assert all(c.id != o.id for o in CASES), c.id
    CASES.append(c)


# CLI11's own usage errors keep CLI11's wording and exit codes (not `program: ...`).
USAGE = dict(prefix=False)
NUM = r"is not a number"
RANGE = r"is out of range \(allowed: "
NEG = r"is negative \(allowed: "

# ---------------------------------------------------------------- extract
X = "extract"
K = ["--extractor", "kstrong"]
add("x-ok-kstrong", X, K + ["--out", "{C}/p.csv", "{RING}"], rc=0, msg=r"1 scan\(s\)",
    present=["{C}/p.csv"], contains=[("{C}/p.csv", r"^azimuth_index,")])
for name in ["ca", "os", "cen2018", "cen2019", "cfear", "bfar"]:
    add(f"x-ok-{name}", X, ["--extractor", name, "--preset", "paper-F2", "--out", "{C}/p.csv",
                            "--image", "{C}/p.png", "{RING}"], rc=0, present=["{C}/p.csv", "{C}/p.png"])
add("x-ok-list", X, ["--list"], rc=0, msg=r"kstrong: ")
add("x-ok-oxford", X, K + ["--out", "{C}/p.csv", "{OX}"], rc=0, msg=r"11 scan\(s\)",
    present=["{C}/p.csv"])
add("x-ok-ranges", X, K + ["--resolution", "0.0432", "--range-offset", "0.5", "--min-range", "5",
                           "--max-range", "60", "--out", "{C}/p.csv", "{RING}"], rc=0)
add("x-devfull", X, K + ["--out", "/dev/full", "{RING}"], msg=r"extract: /dev/full: write failed: No space left",
    before="crash")
add("x-devfull-image", X, K + ["--out", "/dev/full", "--image", "{C}/i.png", "{RING}"],
    msg=r"/dev/full: write failed", absent=["{C}/i.png"])
add("x-devnull", X, K + ["--out", "/dev/null", "{RING}"], rc=0)
add("x-out-is-input", X, K + ["--out", "{C}/s.png", "{C}/s.png"], setup=[("RING", "{C}/s.png")],
    watch=["{C}/s.png"], msg=r"--out .*s\.png: is also the input INPUT", before="lost")
add("x-out-is-input-real", X, K + ["--out", "{S0}", "{S0}"], watch=["{S0}"],
    msg=r"is also the input", before="lost")
add("x-image-is-input", X, K + ["--image", "{C}/s.png", "--out", "{C}/p.csv", "{C}/s.png"],
    setup=[("RING", "{C}/s.png")], watch=["{C}/s.png"], msg=r"--image .*is also the input",
    absent=["{C}/p.csv"], before="lost")
add("x-out-is-image", X, K + ["--out", "{C}/a.png", "--image", "{C}/a.png", "{RING}"],
    msg=r"--image .*is also the output --out", absent=["{C}/a.png"], before="lost")
add("x-out-same-spelled", X, K + ["--out", "{C}/a.csv", "--image", "{C}/./a.csv", "{RING}"],
    msg=r"is also the output --out")
add("x-existing-out-corrupt-input", X, K + ["--out", "{C}/old.csv", "{TRUNC}"],
    setup=[("text:precious\n", "{C}/old.csv")], watch=["{C}/old.csv"], msg=r"truncated\.png",
    before="lost")
add("x-existing-out-bad-folder", X, K + ["--out", "{C}/old.csv", "{BADSEQ}"],
    setup=[("text:precious\n", "{C}/old.csv")], watch=["{C}/old.csv"], msg=r"5\.png", before="lost")
add("x-partial-folder", X, K + ["--out", "{C}/p.csv", "{BADSEQ}"], absent=["{C}/p.csv"],
    msg=r"5\.png", before="lost")
add("x-partial-oxford", X, K + ["--out", "{C}/p.csv", "{OXBAD}"], absent=["{C}/p.csv"],
    msg=r"\.png", before="lost")
add("x-out-in-input-folder", X, K + ["--out", "{BADSEQ}/p.csv", "{BADSEQ}"],
    msg=r"is inside the input folder", absent=["{BADSEQ}/p.csv"])
add("x-out-over-scan", X, K + ["--out", "{OX}/radar.timestamps", "{OX}"],
    msg=r"is inside the input folder", before="lost")
add("x-out-no-folder", X, K + ["--out", "{C}/nodir/p.csv", "{RING}"], msg=r"does not exist")
add("x-out-is-folder", X, K + ["--out", "{C}", "{RING}"], msg=r"is a folder")
add("x-out-empty", X, K + ["--out", "", "{RING}"], msg=r"--out: required")
add("x-no-input", X, K + ["--out", "{C}/p.csv"], msg=r"INPUT: required")
add("x-input-missing", X, K + ["--out", "{C}/p.csv", "{C}/nope.png"], msg=r"no such file")
add("x-input-empty-folder", X, K + ["--out", "{C}/p.csv", "{EMPTYDIR}"], msg=r"holds no \.png")
add("x-input-text", X, K + ["--out", "{C}/p.csv", "{TEXTPNG}"], msg=r"text\.png: not a PNG")
add("x-input-empty-file", X, K + ["--out", "{C}/p.csv", "{EMPTY}"], msg=r"empty\.png")
add("x-input-tiny", X, K + ["--out", "{C}/p.csv", "{TINY}"], msg=r"tiny\.png")
add("x-input-truncated", X, K + ["--out", "{C}/p.csv", "{TRUNC}"], msg=r"truncated\.png",
    absent=["{C}/p.csv"])
add("x-extractor-unknown", X, ["--extractor", "nope", "--out", "{C}/p.csv", "{RING}"],
    msg=r"valid names: ca, cago")
add("x-extractor-empty", X, ["--extractor", "", "--out", "{C}/p.csv", "{RING}"],
    msg=r"--extractor: required")
add("x-preset-unknown", X, K + ["--preset", "paper-F3", "--out", "{C}/p.csv", "{RING}"],
    msg=r"valid presets")
for i, (param, pattern, before) in enumerate([
        ("k=x", r"kstrong\.k: 'x' is not a whole number", ""),
        ("k=-1", r"kstrong\.k: '-1' " + NEG, ""),
        ("k=1.5", r"'1\.5' is not a whole number", ""),
        ("k=99999999999999999999999", r"is too large", ""),
        ("k=", r"kstrong\.k: empty value", ""),
        ("z_min=nan", r"kstrong\.z_min: 'nan' " + RANGE, ""),
        ("z_min=0.2x", r"unexpected 'x' after '0\.2'", ""),
        ("max_range=1e7", r"'1e7' is above the upper bound 100000", "unclear"),
        ("min_range=-3", r"kstrong\.min_range: '-3' " + RANGE, ""),
        ("bogus=1", r"unknown parameter", ""),
        ("noequals", r"noequals", ""),
]):
    add(f"x-param-kstrong-{i}", X, K + ["--param", param, "--out", "{C}/p.csv", "{RING}"],
        msg=pattern, before=before, absent=["{C}/p.csv"])
for i, (name, param, pattern, before) in enumerate([
        ("cfear", "r=1e9", r"cfear\.r: '1e9' is above the upper bound 100000", "unclear"),
        ("cfear", "r=0", r"cfear\.r: '0' " + RANGE, ""),
        ("cfear", "f=-1", r"cfear\.f: '-1' " + RANGE, ""),
        ("cen2019", "l_max=1000000000", r"is above the upper bound 100000000", "unclear"),
        ("cen2019", "l_max=1e9", r"cen2019\.l_max: '1e9' is not a whole number", "unclear"),
        ("cen2019", "l_max=0", r"cen2019\.l_max: '0' " + RANGE, ""),
        ("cen2018", "zq=0", r"cen2018\.zq: '0' " + RANGE, ""),
        ("cen2018", "multipath=maybe", r"is not a boolean", ""),
        ("ca", "threshold=0", r"ca\.threshold: '0' " + RANGE, "silent"),
        ("ca", "threshold=-1", r"ca\.threshold: '-1' " + RANGE, "silent"),
        ("bfar", "threshold=0", r"bfar\.threshold: '0' " + RANGE, "silent"),
        ("os", "threshold=nan", r"os\.threshold: 'nan' " + RANGE, ""),
        ("ca", "guard=-1", r"ca\.guard: '-1' " + NEG, ""),
        ("os", "k=x", r"os\.k: 'x' is not a whole number", ""),
        ("ca", "fidelity=exact", r"is not a fidelity", ""),
        ("vi", "max_range=inf", r"vi\.max_range: 'inf' " + RANGE, ""),
]):
    add(f"x-param-{name}-{i}", X, ["--extractor", name, "--param", param, "--out", "{C}/p.csv",
                                   "{RING}"], msg=pattern, before=before, absent=["{C}/p.csv"])
for i, (opt, value, pattern, before) in enumerate([
        ("--resolution", "0", RANGE, ""),
        ("--resolution", "-1", RANGE, ""),
        ("--resolution", "nan", RANGE, ""),
        ("--resolution", "abc", NUM, ""),
        ("--resolution", "4.32cm", r"unexpected 'cm' after '4\.32'", ""),
        ("--resolution", "1e9", r"above the upper bound 2", "silent"),
        ("--range-offset", "-1000", RANGE, "silent"),
        ("--range-offset", "1e9", r"above the upper bound 10", "silent"),
        ("--range-offset", "nan", RANGE, ""),
        ("--min-range", "-1", RANGE, ""),
        ("--min-range", "nan", RANGE, ""),
        ("--max-range", "-0.5", RANGE, ""),
        ("--max-range", "1e300", r"above the upper bound 100000", "unclear"),
        ("--max-range", "-5", RANGE, ""),
        ("--max-range", "", r"--max-range: empty value", ""),
]):
    add(f"x-opt-{i}", X, K + [opt, value, "--out", "{C}/p.csv", "{RING}"],
        msg=("" if pattern.startswith("--") else opt + r": .*") + pattern, before=before,
        absent=["{C}/p.csv"])
add("x-min-above-max", X, K + ["--min-range", "50", "--max-range", "10", "--out", "{C}/p.csv",
                               "{RING}"], msg=r"min_range")
# Dataset specs, as every program reads them (#12 item 11; eval::open_dataset).
add("x-spec-oxford", X, K + ["--preset", "auto", "--out", "{C}/p.csv", "oxford:{OX}"], rc=0,
    msg=r"kstrong \(defaults\): 11 scan\(s\), [0-9]+ points \([0-9.]+ per scan, extractor output\)",
    present=["{C}/p.csv"])
add("x-spec-typo", X, K + ["--out", "{C}/p.csv", "oxfrd:{OX}"],
    msg=r"extract: .*oxfrd.*unknown dataset kind 'oxfrd'; valid forms: oxford:DIR, boreas:DIR, radiate:DIR",
    absent=["{C}/p.csv"])
add("x-spec-missing", X, K + ["--out", "{C}/p.csv", "oxford:{C}/nope"], msg=r"nope: folder not found",
    absent=["{C}/p.csv"])
add("x-spec-out-in-input", X, K + ["--out", "{OX}/p.csv", "oxford:{OX}"],
    msg=r"is inside the input folder", absent=["{OX}/p.csv"])
add("x-unknown-option", X, K + ["--bogus", "--out", "{C}/p.csv", "{RING}"], rc=109,
    msg=r"not expected", **USAGE)

# ---------------------------------------------------------------- cfar_curves
F = "cfar_curves"
add("f-ok", F, ["--trials", "200", "--out", "{C}/curves"], rc=0, msg=r"wrote .*pd_vs_snr\.svg",
    present=["{C}/curves/pd_vs_snr.svg", "{C}/curves/pfa_vs_t.svg"], timeout=60)
for i, (opt, value, pattern, before) in enumerate([
        ("--pfa", "0", RANGE + r"a number in \(0, 1\)", "crash"),
        ("--pfa", "1", RANGE, "crash"),
        ("--pfa", "-1", RANGE, "crash"),
        ("--pfa", "nan", RANGE, "crash"),
        ("--pfa", "2", RANGE, "crash"),
        ("--pfa", "1e-4x", r"unexpected 'x'", ""),
        ("--os-k", "0", RANGE + r"an integer in \[1, 100\]", "crash"),
        ("--os-k", "101", RANGE, "crash"),
        ("--os-k", "-1", NEG, ""),
        ("--trials", "-1", NEG, "crash"),
        ("--trials", "0", RANGE + r"an integer in \[100, ", "silent"),
        ("--trials", "99", RANGE, ""),
        ("--trials", "1e5", r"is not a whole number", ""),
        ("--trials", "100000000", r"is above the upper bound 10000000", ""),
]):
    add(f"f-opt-{i}", F, [opt, value, "--out", "{C}/curves"], msg=r"cfar_curves: " + opt + ": .*" + pattern,
        before=before, absent=["{C}/curves"])
add("f-out-file", F, ["--trials", "200", "--out", "{C}/file"], setup=[("text:keep\n", "{C}/file")],
    watch=["{C}/file"], msg=r"--out .*file: is a file; expected a folder", before="crash")
add("f-out-devfull", F, ["--trials", "200", "--out", "/dev/full"], msg=r"is a file; expected a folder",
    before="crash")
add("f-out-unwritable", F, ["--trials", "200", "--out", "/proc/radar_extract_curves"],
    msg=r"cfar_curves: .*(denied|No such file|cannot)", before="crash")
add("f-unknown-option", F, ["--nope"], rc=109, msg=r"not expected", **USAGE)

# ---------------------------------------------------------------- odometry
O = "odometry"
SIM = ["--dataset", "sim-F2-short", "--extractor", "kstrong", "--preset", "paper-F2"]
OXD = ["--dataset", "oxford:{OX}", "--extractor", "kstrong", "--quiet"]
add("o-ok-sim", O, SIM + ["--out", "{C}/o.tum", "--param", "sim.max_frames=6", "--quiet"], rc=0,
    msg=r"wrote .*o\.tum \(6 poses", present=["{C}/o.tum"], absent=["{C}/o.tum.partial"],
    timeout=90)
add("o-ok-oxford", O, OXD + ["--out", "{C}/o.tum", "--plot", "{C}/o.svg"], rc=0,
    msg=r"wrote .*o\.tum \(11 poses", present=["{C}/o.tum", "{C}/o.svg"], timeout=90)
add("o-out-is-gt", O, OXD + ["--out", "{OXGT}"], msg=r"--out .*: is inside the input folder",
    before="lost")
add("o-out-is-scan", O, OXD + ["--out", "{S0}"], msg=r"is inside the input folder", before="lost")
add("o-plot-is-timestamps", O, OXD + ["--out", "{C}/o.tum", "--plot", "{OXTS}"],
    msg=r"--plot .*radar\.timestamps: is inside the input folder", before="lost",
    absent=["{C}/o.tum"])
add("o-out-is-plot", O, SIM + ["--out", "{C}/t.tum", "--plot", "{C}/t.tum"],
    msg=r"--plot .*: is also the output --out", before="lost", absent=["{C}/t.tum"])
add("o-corrupt-mid", O, ["--dataset", "oxford:{OXBAD}", "--extractor", "kstrong", "--quiet",
                         "--out", "{C}/o.tum"], rc=2,
    msg=r"odometry: .*\.png.*after 5 scans; their trajectory is in .*o\.tum\.partial",
    present=["{C}/o.tum.partial"], absent=["{C}/o.tum"], before="lost", timeout=90)
add("o-skip-bad", O, ["--dataset", "oxford:{OXBAD}", "--extractor", "kstrong", "--quiet",
                      "--out", "{C}/o.tum", "--skip-bad-scans"], rc=0,
    msg=r"skipped 1 unreadable scan", present=["{C}/o.tum"], absent=["{C}/o.tum.partial"],
    contains=[("{C}/o.tum", r"(?s)(\n.*){9}")], timeout=90)
add("o-out-no-folder", O, OXD + ["--out", "{C}/nodir/o.tum"], msg=r"does not exist", before="lost",
    timeout=10)
add("o-plot-no-folder", O, OXD + ["--out", "{C}/o.tum", "--plot", "{C}/nodir/o.svg"],
    msg=r"does not exist", before="lost", absent=["{C}/o.tum"], timeout=10)
# the plot fails at its commit (a device is copied to, not renamed onto): the trajectory is
# still published, reported, and no checkpoint is left beside it
add("o-plot-devfull", O, OXD + ["--out", "{C}/o.tum", "--plot", "/dev/full"],
    msg=r"wrote .*o\.tum \(11 poses[\s\S]*odometry: /dev/full: write failed",
    present=["{C}/o.tum"], absent=["{C}/o.tum.partial"], timeout=30)
add("o-out-devfull", O, SIM + ["--out", "/dev/full", "--param", "sim.max_frames=3", "--quiet"],
    msg=r"odometry: /dev/full: write failed", timeout=90)
add("o-out-existing-kept-on-failure", O, OXD + ["--out", "{C}/o.tum", "--param", "k=-1"],
    setup=[("text:precious\n", "{C}/o.tum")], watch=["{C}/o.tum"], msg=NEG)
for i, (param, pattern, before) in enumerate([
        ("io.range_resolution=4.32cm", r"--param io\.range_resolution: '4\.32cm' is not a number: unexpected 'cm'", "silent"),
        ("io.range_resolution=abc", r"io\.range_resolution: 'abc' " + NUM, "unclear"),
        ("io.range_resolution=0", RANGE, ""),
        ("io.range_resolution=-1", RANGE, ""),
        ("io.range_resolution=nan", RANGE, ""),
        ("io.range_resolution=1e9", r"above the upper bound 2", ""),
        ("io.range_offset=1e9", r"above the upper bound 10", ""),
        ("io.range_offset=nan", RANGE, ""),
        ("io.bogus=1", r"valid io keys: range_offset, range_resolution", ""),
        ("icp.max_iterations=4294967297", r"'4294967297' " + RANGE + r"an integer in \[1, 1000\]", "silent"),
        ("icp.max_iterations=-1", NEG, ""),
        ("icp.max_iterations=abc", r"is not a whole number", ""),
        ("icp.map_lifetime_scans=1e3", r"is not a whole number", ""),
        ("icp.voxel_size_m=abc", NUM, ""),
        ("icp.voxel_size_m=nan", RANGE, ""),
        ("icp.voxel_size_m=1.5m", r"unexpected 'm' after '1\.5'", ""),
        ("icp.bootstrap=maybe", r"'maybe' is not a boolean \(allowed: true, false", ""),
        ("icp.loss=l3", r"valid: l2, cauchy, huber", ""),
        ("icp.bogus=1", r"unknown; valid: voxel_size_m", ""),
        ("sim.length_m=nan", r"sim\.length_m: 'nan' " + RANGE, "silent"),
        ("sim.length_m=-5", r"sim\.length_m: '-5' " + RANGE, "silent"),
        ("sim.length_m=0", RANGE, ""),
        ("sim.length_m=1e12", r"sim\.length_m: '1e12' is above the upper bound 100000 \(the whole drive", "crash"),
        ("sim.speed_mps=-1", RANGE, ""),
        ("sim.speed_mps=nan", RANGE, ""),
        ("sim.speed_mps=1000", r"above the upper bound 60", ""),
        ("sim.max_frames=-1", r"sim\.max_frames: '-1' " + NEG, "silent"),
        ("sim.max_frames=0", RANGE, ""),
        ("sim.max_frames=abc", r"is not a whole number", "unclear"),
        ("sim.sequence=99", r"sequence '99': not in sim-F2-short \(0 sim-F2-short-train-0, 1 sim-F2-short-test-0\)", ""),
        ("sim.sequence=-1", r"sequence '-1': not in sim-F2-short", ""),
        ("sim.sequence=sim-F2-test-0", r"sequence 'sim-F2-test-0': not in sim-F2-short", ""),
        ("io.range_resolution=0.0596", r"apply to recorded scans only", ""),
        ("sim.bogus=1", r"unknown; valid: speed_mps, length_m", ""),
        ("k=-1", r"kstrong\.k: '-1' " + NEG, ""),
        ("noequals", r"noequals", ""),
]):
    add(f"o-param-{i}", O, SIM + ["--out", "{C}/o.tum", "--param", param], msg=r"odometry: .*" + pattern,
        before=before, absent=["{C}/o.tum"], timeout=20)
for i, (opt, value, pattern, before) in enumerate([
        ("--max-kitti-percent", "nan", RANGE + "a number > 0", "silent"),
        ("--max-kitti-percent", "-1", RANGE, "silent"),
        ("--max-kitti-percent", "0", RANGE, "silent"),
        ("--max-kitti-percent", "abc", NUM, ""),
        ("--max-kitti-percent", "1%", r"unexpected '%'", ""),
]):
    add(f"o-opt-{i}", O, SIM + ["--out", "{C}/o.tum", opt, value], msg=r"odometry: " + opt + ": .*" + pattern,
        before=before, absent=["{C}/o.tum"], timeout=20)
# The odometry layer's own limits (issue #16's UBSan findings and the quadratic search).
add("o-voxel-tiny", O, SIM + ["--out", "{C}/o.tum", "--param", "sim.max_frames=3", "--param",
                              "icp.voxel_size_m=1e-300"], msg=r"odometry: .*voxel_size_m", before="crash",
    absent=["{C}/o.tum"], timeout=60)
add("o-search-huge", O, SIM + ["--out", "{C}/o.tum", "--param", "sim.max_frames=3", "--param",
                               "icp.initial_search_m=1e9"], msg=r"odometry: .*initial_search_m",
    before="hang", absent=["{C}/o.tum"], timeout=60)
# A scan whose row time is INT64_MAX: refused, naming the row and the file, no overflow (UBSan).
add("o-row-time-int64-max", O, ["--dataset", "oxford:{TIMESEQ}", "--extractor", "kstrong", "--quiet",
                                "--out", "{C}/o.tum"], rc=2,
    msg=r"odometry: .*azimuth row 399 .*9223372036854775807.*after 2 scans.*the scan: .*timeseq/radar/1547131046853776\.png",
    before="crash", absent=["{C}/o.tum"], present=["{C}/o.tum.partial"], timeout=60)
# One resolver (#12 items 6, 7, 11): io.* and sim.max_frames for every layout, radiate:DIR, one
# numbering, --preset auto per sequence, both point counts.
add("o-ok-oxford-io", O, OXD + ["--out", "{C}/o.tum", "--param", "io.range_resolution=0.0596",
                                "--param", "sim.max_frames=5"], rc=0,
    msg=r"11 scans|5 scans, 3768 bins at 0\.0596 m/bin", timeout=60)
add("o-ok-radiate", O, ["--dataset", "radiate:{RAD}", "--extractor", "kstrong", "--preset", "auto",
                        "--quiet", "--out", "{C}/o.tum", "--param", "sim.max_frames=4"], rc=0,
    msg=r"radiate_tiny with kstrong \(defaults\), 4 scans, 576 bins at 0\.17361 m/bin(?s:.*)"
        r"points per scan: [0-9.]+ extracted \(as extract counts\), [0-9.]+ used by the ICP",
    present=["{C}/o.tum"], timeout=60)
add("o-ok-sim-by-name", O, ["--dataset", "sim-F2-short/sim-F2-short-train-0", "--extractor",
                            "kstrong", "--preset", "auto", "--quiet", "--out", "{C}/o.tum",
                            "--param", "sim.max_frames=3"], rc=0,
    msg=r"sim-F2-short-train-0 with kstrong \(paper-F2\), 3 scans", timeout=60)
add("o-ok-sim-default", O, ["--dataset", "sim-F1-short", "--extractor", "kstrong", "--preset", "auto",
                            "--quiet", "--out", "{C}/o.tum", "--param", "sim.max_frames=3"], rc=0,
    msg=r"sim-F1-short-test-0 with kstrong \(paper-F1\), 3 scans", timeout=60)
add("o-sim-param-on-recorded", O, OXD + ["--out", "{C}/o.tum", "--param", "sim.speed_mps=5"],
    msg=r"odometry: .*apply to simulated datasets only", absent=["{C}/o.tum"], timeout=20)
add("o-radiate-folder-missing", O, ["--dataset", "radiate:{EMPTYDIR}", "--extractor", "kstrong",
                                    "--out", "{C}/o.tum"],
    msg=r"odometry: .*emptydir: holds no radiate sequence", absent=["{C}/o.tum"], timeout=20)
add("o-format-unknown", O, SIM + ["--out", "{C}/o.tum", "--format", "xml"], rc=105,
    msg=r"--format", **USAGE)
add("o-dataset-typo", O, ["--dataset", "oxfrd:{EMPTYDIR}", "--extractor", "kstrong", "--out",
                          "{C}/o.tum"],
    msg=r"odometry: --dataset oxfrd:.*unknown dataset kind 'oxfrd'; valid forms: oxford:DIR, boreas:DIR, radiate:DIR.*sim-NAME",
    before="unclear", absent=["{C}/o.tum"], timeout=20)
add("o-dataset-bare-folder", O, ["--dataset", "{EMPTYDIR}", "--extractor", "kstrong", "--out",
                                 "{C}/o.tum"], msg=r"odometry: .*a folder needs its layout named",
    absent=["{C}/o.tum"], timeout=20)
add("o-dataset-unknown-sim", O, ["--dataset", "sim-F9", "--extractor", "kstrong", "--out",
                                 "{C}/o.tum"], msg=r"odometry: .*sim-F9", absent=["{C}/o.tum"])
add("o-dataset-missing-dir", O, ["--dataset", "oxford:{C}/nope", "--extractor", "kstrong",
                                 "--out", "{C}/o.tum"], msg=r"odometry: .*nope", absent=["{C}/o.tum"])
add("o-dataset-boreas-empty", O, ["--dataset", "boreas:{EMPTYDIR}", "--extractor", "kstrong",
                                  "--out", "{C}/o.tum"], msg=r"odometry: .*emptydir",
    absent=["{C}/o.tum"])
add("o-extractor-unknown", O, ["--dataset", "sim-F2-short", "--extractor", "nope", "--out",
                               "{C}/o.tum"], msg=r"valid names", absent=["{C}/o.tum"])
add("o-no-dataset", O, ["--extractor", "kstrong", "--out", "{C}/o.tum"], rc=106,
    msg=r"--dataset is required", **USAGE)
add("o-no-out", O, ["--dataset", "sim-F2-short", "--extractor", "kstrong"], rc=106,
    msg=r"--out is required", **USAGE)

# ---------------------------------------------------------------- evaluate
V = "evaluate"


def kitti_expected(step=10, frames=601, lengths=range(100, 900, 100)):
    """The fixtures' exact KITTI t_err/L: 1 m per pose, the estimate 2 % long; the devkit's
    segment ends one pose past L (its distance must exceed L), so each error is 0.02 (L+1)/L."""
    e = [0.02 * (L + 1) / L for L in lengths for f in range(0, frames, step) if f + L + 1 < frames]
    return f"{sum(e) / len(e):.9f}"


KI = ["--gt", "{GT_K}", "--est", "{EST_K}"]
TU = ["--format", "tum", "--gt", "{GT_T}", "--est", "{EST_T}"]
add("v-ok-kitti", V, KI + ["--expect-t", kitti_expected(), "--tolerance", "1e-6"], rc=0,
    msg=r"checks passed")
add("v-ok-kitti-double", V, KI + ["--double", "--expect-t", kitti_expected(), "--tolerance", "1e-9"],
    rc=0, msg=r"checks passed")
add("v-ok-tum", V, TU + ["--expect-t", kitti_expected(), "--tolerance", "1e-6"], rc=0,
    msg=r"checks passed")
add("v-ok-plots", V, KI + ["--plot", "{C}/e.svg", "--trajectory-plot", "{C}/t.svg"], rc=0,
    present=["{C}/e.svg", "{C}/t.svg"], contains=[("{C}/e.svg", r"</svg>")])
add("v-ok-step", V, KI + ["--step", "1", "--expect-t", kitti_expected(1), "--tolerance", "1e-6"], rc=0,
    msg=r"checks passed")
add("v-check-fails", V, KI + ["--expect-t", "0.0201", "--tolerance", "1e-6"], rc=1,
    msg=r"CHECK FAILED: t_err/L", prefix=False)
for i, (opt, value, pattern, before) in enumerate([
        ("--tolerance", "nan", RANGE + "a number >= 0", "silent"),
        ("--tolerance", "-1", RANGE, "silent"),
        ("--tolerance", "1e-4x", r"unexpected 'x'", ""),
        ("--expect-t", "nan", RANGE, "silent"),
        ("--expect-t", "inf", RANGE, ""),
        ("--expect-t", "-0.5", RANGE, ""),
        ("--expect-r", "nan", RANGE, "silent"),
        ("--expect-r", "abc", NUM, ""),
        ("--step", "-1", NEG, "silent"),
        ("--step", "0", RANGE + r"an integer >= 1", ""),
        ("--step", "2.5", r"is not a whole number", ""),
        ("--step", "", r"empty value", ""),
]):
    args = KI + [opt, value] + (["--expect-t", "0.5"] if opt == "--tolerance" else [])
    add(f"v-opt-{i}", V, args, msg=r"evaluate: " + opt + ": .*" + pattern, before=before)
add("v-plot-is-est", V, KI + ["--plot", "{EST_K}"], msg=r"--plot .*est\.txt: is also the input --est",
    before="lost")
add("v-tplot-is-gt", V, KI + ["--trajectory-plot", "{GT_K}"], msg=r"is also the input --gt",
    before="lost")
add("v-plots-same", V, KI + ["--plot", "{C}/a.svg", "--trajectory-plot", "{C}/a.svg"],
    msg=r"is also the output --plot", absent=["{C}/a.svg"])
add("v-plot-no-folder", V, KI + ["--plot", "{C}/nodir/a.svg"], msg=r"does not exist")
add("v-plot-devfull", V, KI + ["--plot", "/dev/full"], msg=r"evaluate: /dev/full: write failed")
add("v-plot-existing-kept", V, ["--gt", "{GT_SHORT}", "--est", "{GT_SHORT}", "--plot", "{C}/a.svg"],
    setup=[("text:precious\n", "{C}/a.svg")], watch=["{C}/a.svg"], rc=2, prefix=False,
    msg=r"too short")
add("v-tum-repeat", V, ["--format", "tum", "--gt", "{GT_DUP}", "--est", "{EST_T}"],
    msg=r"evaluate: .*gt_repeat\.tum:11: time [0-9]+ us is not after", before="unclear")
add("v-too-short", V, ["--gt", "{GT_SHORT}", "--est", "{GT_SHORT}"], rc=2, msg=r"too short",
    prefix=False)
add("v-gt-nan", V, ["--gt", "{GT_NAN}", "--est", "{GT_NAN}"], msg=r"nan\.txt:2: field")
add("v-gt-badrot", V, ["--gt", "{GT_BADROT}", "--est", "{GT_BADROT}"], msg=r"badrot\.txt:1: .*rotation")
add("v-gt-missing", V, ["--gt", "{C}/nope.txt", "--est", "{EST_K}"], msg=r"nope\.txt: (cannot open|file not found)")
add("v-gt-binary", V, ["--gt", "{RING}", "--est", "{EST_K}"], msg=r"ring\.png:[0-9]+: ")
add("v-count-mismatch", V, ["--gt", "{GT_K}", "--est", "{GT_SHORT}"], msg=r"evaluate: .*(pose|size|frames|count)")
add("v-tum-on-kitti", V, ["--format", "tum", "--gt", "{GT_K}", "--est", "{EST_K}"], msg=r"gt\.txt:1: ")
add("v-format-unknown", V, KI + ["--format", "xml"], rc=105, msg=r"--format", **USAGE)
add("v-no-gt", V, ["--est", "{EST_K}"], rc=106, msg=r"--gt is required", **USAGE)

# ---------------------------------------------------------------- simulate
S = "simulate"
SC = ["--scene", "{SCENE}", "--quiet"]
add("s-ok-dataset", S, ["--dataset", "sim-F2-short", "--frames", "2", "--out", "{C}/s", "--quiet",
                        "--check"], rc=0, timeout=90)
add("s-ok-scene", S, SC + ["--frames", "3", "--out", "{C}/s"], rc=0,
    present=["{C}/s/scene/applanix/radar_poses.csv"],
    contains=[("{C}/s/scene/applanix/radar_poses.csv", r"^[^\n]*\n[^\n]*\n[^\n]*\n[^\n]*\n?$")])
add("s-rerun-shorter", S, SC + ["--frames", "1", "--out", "{C}/s"], rc=0,
    pre=[SC + ["--frames", "4", "--out", "{C}/s"]],
    contains=[("{C}/s/scene/applanix/radar_poses.csv", r"^[^\n]*\n[^\n]*\n?$")], before="lost")
add("s-foreign-file", S, SC + ["--frames", "1", "--out", "{C}/s"],
    setup=[("text:my notes\n", "{C}/s/scene/notes.txt")], watch=["{C}/s/scene/notes.txt"],
    msg=r"simulate: .*scene: holds notes\.txt, which simulate did not write")
for i, (opt, value, pattern, before) in enumerate([
        ("--frames", "-1", NEG, "silent"),
        ("--frames", "abc", r"is not a whole number", ""),
        ("--frames", "1.5", r"is not a whole number", ""),
        ("--seed", "-1", NEG, ""),
        ("--seed", "18446744073709551616", r"is too large", ""),
]):
    add(f"s-opt-{i}", S, SC + [opt, value, "--out", "{C}/s"], msg=r"simulate: " + opt + ": .*" + pattern,
        before=before, absent=["{C}/s"])
add("s-no-out", S, SC, msg=r"--out: an output folder is required")
add("s-dataset-unknown", S, ["--dataset", "sim-F9", "--out", "{C}/s"], msg=r"sim-F9", absent=["{C}/s"])
add("s-sequence-unknown", S, ["--dataset", "sim-F2-short", "--sequence", "99", "--out", "{C}/s"],
    msg=r"sequence '99': not in sim-F2-short \(0 sim-F2-short-train-0, 1 sim-F2-short-test-0\)",
    absent=["{C}/s"])
# One numbering with odometry (#12 item 7): names work, the default is the first testing one.
add("s-sequence-by-name", S, ["--dataset", "sim-F2-short", "--sequence", "sim-F2-short-train-0",
                              "--frames", "1", "--out", "{C}/s", "--quiet"], rc=0,
    present=["{C}/s/sim-F2-short-train-0/applanix/radar_poses.csv"], timeout=60)
add("s-sequence-default", S, ["--dataset", "sim-F2-short", "--frames", "1", "--out", "{C}/s"], rc=0,
    msg=r"wrote 1 scans to .*sim-F2-short-test-0", timeout=60)
# A scene dated on the wrong side of the Boreas firmware date is refused (#12 item 3).
add("s-scene-wrong-date", S, ["--scene", "{SCENE_EARLY_F2}", "--profile", "F2", "--frames", "1",
                              "--out", "{C}/s", "--quiet"],
    msg=r"simulate: .*a reader of this folder infers 0\.0596 m/bin", absent=["{C}/s/scene_early_f2"])
add("s-profile-unknown", S, ["--scene", "{SCENE}", "--profile", "F3", "--out", "{C}/s"],
    msg=r"simulate: .*F3", absent=["{C}/s"])
add("s-scene-missing", S, ["--scene", "{C}/nope.json", "--out", "{C}/s"], msg=r"nope\.json: cannot open")
for i, (scene, pattern, before) in enumerate([
        ("SCENE_NEGCOUNT", r"count", "crash"),
        ("SCENE_HUGECOUNT", r"count", ""),
        ("SCENE_LONG", r"duration", "crash"),
        ("SCENE_NODRIVE", r"missing \"drive\"", ""),
        ("SCENE_BADJSON", r"not valid JSON", ""),
        ("SCENE_BADVEC", r"walls\[0\]\.a: expected \[x, y\]", ""),
        ("SCENE_ZERODUR", r"duration_s must be > 0", ""),
        ("SCENE_NANDUR", r"duration_s|bad field", ""),
        ("SCENE_BADSTART", r"drive\.start: expected \[x, y, heading\]", ""),
        ("SCENE_NOTOBJ", r"expected a JSON object", ""),
        ("SCENE_NEGRADIUS", r"radius", ""),
]):
    add(f"s-scene-{i}", S, ["--scene", "{" + scene + "}", "--out", "{C}/s", "--quiet"],
        msg=r"simulate: .*" + scene.lower() + r"\.json.*" + pattern, before=before, absent=["{C}/s"],
        timeout=20)
add("s-out-is-file", S, SC + ["--frames", "1", "--out", "{C}/f"], setup=[("text:keep\n", "{C}/f")],
    watch=["{C}/f"], msg=r"simulate: ")
add("s-unknown-option", S, ["--nope"], rc=109, msg=r"not expected", **USAGE)

# ---------------------------------------------------------------- render_scan
R = "render_scan"
add("r-ok", R, ["{RING}", "--out", "{C}/r.png", "--check"], rc=0, present=["{C}/r.png"])
add("r-ok-real", R, ["{S0}", "--out", "{C}/r.png", "--check"], rc=0, present=["{C}/r.png"])
add("r-out-is-input", R, ["{C}/s.png", "--out", "{C}/s.png"], setup=[("RING", "{C}/s.png")],
    watch=["{C}/s.png"], msg=r"render_scan: --out .*is also the input", before="lost")
add("r-out-devfull", R, ["{RING}", "--out", "/dev/full"], msg=r"render_scan: /dev/full: write failed")
add("r-out-no-folder", R, ["{RING}", "--out", "{C}/nodir/r.png"], msg=r"does not exist")
add("r-out-folder", R, ["{RING}", "--out", "{C}"], msg=r"is a folder")
add("r-existing-kept", R, ["{TRUNC}", "--out", "{C}/r.png"], setup=[("text:precious\n", "{C}/r.png")],
    watch=["{C}/r.png"], msg=r"truncated\.png")
for i, (opt, value, pattern) in enumerate([
        ("--extent", "0", RANGE), ("--extent", "-1", RANGE), ("--extent", "nan", RANGE),
        ("--extent", "1e9", r"extent_m / metres_per_pixel"),
        ("--mpp", "0", RANGE), ("--mpp", "nan", RANGE), ("--mpp", "1e-9", r"extent_m / metres_per_pixel"),
        ("--gamma", "0", RANGE), ("--gamma", "inf", RANGE),
        ("--resolution", "0", RANGE), ("--resolution", "1e9", r"above the upper bound 2"),
        ("--offset", "1e9", r"above the upper bound 10"), ("--offset", "x", NUM),
]):
    add(f"r-opt-{i}", R, ["{RING}", "--out", "{C}/r.png", opt, value],
        msg=r"render_scan: .*" + pattern, absent=["{C}/r.png"])
add("r-input-text", R, ["{TEXTPNG}", "--out", "{C}/r.png"], msg=r"text\.png: not a PNG",
    absent=["{C}/r.png"])
add("r-input-missing", R, ["{C}/nope.png", "--out", "{C}/r.png"], rc=105, msg=r"nope\.png", **USAGE)

# ---------------------------------------------------------------- compare_extractors
M = "compare_extractors"
MS = ["--dataset", "sim-F2-short", "--out", "{C}/cmp", "--quiet"]
add("m-ok", M, MS + ["--extractors", "kstrong", "--max-frames", "3", "--no-odometry"], rc=0,
    present=["{C}/cmp/report.md"], timeout=90)
add("m-extractors-empty", M, MS + ["--extractors", ""], msg=r"compare_extractors: --extractors '': names no extractor",
    before="silent", absent=["{C}/cmp"])
add("m-extractors-comma", M, MS + ["--extractors", ","], msg=r"names no extractor", absent=["{C}/cmp"])
add("m-extractors-twice", M, MS + ["--extractors", "kstrong,kstrong"], msg=r"names 'kstrong' twice",
    before="unclear", absent=["{C}/cmp"])
add("m-extractors-unknown", M, MS + ["--extractors", "kstrong,nope"], msg=r"nope", absent=["{C}/cmp"])
add("m-max-frames-neg", M, MS + ["--max-frames", "-1"], msg=r"--max-frames: '-1' " + NEG,
    before="silent", absent=["{C}/cmp"])
add("m-max-frames-text", M, MS + ["--max-frames", "ten"], msg=r"is not a whole number",
    absent=["{C}/cmp"])
# One resolver (#12 items 6, 11): the dataset-spec forms and the recorded scans' io.* overrides.
add("m-dataset-typo", M, ["--dataset", "oxfrd:{EMPTYDIR}", "--out", "{C}/cmp", "--quiet"],
    msg=r"compare_extractors: --dataset oxfrd:.*unknown dataset kind 'oxfrd'; valid forms: oxford:DIR",
    absent=["{C}/cmp"])
add("m-dataset-radiate-empty", M, ["--dataset", "radiate:{EMPTYDIR}", "--out", "{C}/cmp", "--quiet"],
    msg=r"compare_extractors: .*emptydir: holds no radiate sequence", absent=["{C}/cmp"])
add("m-io-on-sim", M, ["--dataset", "sim-F2-short", "--out", "{C}/cmp", "--quiet", "--param",
                       "io.range_resolution=0.0596"],
    msg=r"compare_extractors: --param io\.\*: applies to recorded scans only", absent=["{C}/cmp"])
add("m-io-bad-value", M, ["--dataset", "sim-F2-short", "--out", "{C}/cmp", "--quiet", "--param",
                          "io.range_resolution=4cm"],
    msg=r"compare_extractors: --param io\.range_resolution: '4cm' is not a number", absent=["{C}/cmp"])
add("m-io-bad-key", M, ["--dataset", "sim-F2-short", "--out", "{C}/cmp", "--quiet", "--param",
                        "io.resolution=1"], msg=r"valid io keys: range_offset, range_resolution",
    absent=["{C}/cmp"])
add("m-ok-oxford-io", M, ["--dataset", "oxford:{OX}", "--extractors", "kstrong", "--no-odometry",
                          "--max-frames", "2", "--quiet", "--out", "{C}/cmp", "--param",
                          "io.range_resolution=0.0596"], rc=0,
    present=["{C}/cmp/report.csv"], contains=[("{C}/cmp/report.csv", r"kstrong,defaults,oxford_tiny,")],
    timeout=60)
add("m-dataset-unknown", M, ["--dataset", "sim-F9", "--out", "{C}/cmp"], msg=r"sim-F9", absent=["{C}/cmp"])
add("m-param-form", M, MS + ["--param", "k=3"], msg=r"expected NAME\.KEY=VALUE", absent=["{C}/cmp"])
add("m-param-not-run", M, MS + ["--extractors", "kstrong", "--param", "ca.threshold=1"],
    msg=r"is not being run", absent=["{C}/cmp"])
add("m-param-bad", M, MS + ["--extractors", "kstrong", "--param", "kstrong.k=-1"], msg=NEG,
    absent=["{C}/cmp"])
add("m-split-unknown", M, MS + ["--split", "validation"], rc=105, msg=r"--split", **USAGE)

# ---------------------------------------------------------------- session 18's audit
# Scans of the wrong PNG layout (16-bit, RGB, palette, a width no Navtech layout has), an
# output under a file, an empty trajectory file, Slurm job sizes read as strict counts, and the
# three programs without options (quickstart, custom_cfar, custom_extractor).
for key, pattern in [("G16", r"16-bit PNG"), ("RGB", r"colour PNG \(colour type 2\)"),
                     ("PALETTE", r"colour PNG \(colour type 3\)"),
                     ("WIDE", r"unknown Navtech layout with 3989 range bins")]:
    name = key.lower()
    add(f"x-layout-{name}", X, K + ["--out", "{C}/p.csv", "{" + key + "}"],
        msg=r"extract: .*" + name + r"\.png: " + pattern, absent=["{C}/p.csv"])
    add(f"r-layout-{name}", R, ["{" + key + "}", "--out", "{C}/r.png"],
        msg=r"render_scan: .*" + name + r"\.png: " + pattern, absent=["{C}/r.png"])
UNDER_FILE = dict(setup=[("text:keep\n", "{C}/f")], watch=["{C}/f"])
add("x-out-under-file", X, K + ["--out", "{C}/f/p.csv", "{RING}"],
    msg=r"extract: .*f/p\.csv: its folder .*f is not a folder", **UNDER_FILE)
add("x-image-under-file", X, K + ["--out", "{C}/p.csv", "--image", "{C}/f/i.png", "{RING}"],
    msg=r"f/i\.png: its folder .*f is not a folder", absent=["{C}/p.csv"], **UNDER_FILE)
add("x-threads-huge", X, K + ["--threads", "99999999", "--out", "{C}/p.csv", "{RING}"],
    msg=r"extract: --threads: '99999999' is above the upper bound 1024", absent=["{C}/p.csv"])
add("o-plot-one-scan", O, SIM + ["--param", "sim.max_frames=1", "--quiet", "--out", "{C}/o.tum",
                                 "--plot", "{C}/o.svg"], rc=0,
    msg=r"odometry: --plot .*o\.svg: not written: ground truth at one scan only",
    present=["{C}/o.tum"], absent=["{C}/o.svg", "{C}/o.tum.partial"])
add("o-out-under-file", O, SIM + ["--out", "{C}/f/o.tum"], msg=r"its folder .*f is not a folder",
    **UNDER_FILE)
add("v-gt-empty", V, ["--gt", "{EMPTY}", "--est", "{EST_K}"], msg=r"evaluate: .*empty\.png: holds no poses")
add("v-est-empty-tum", V, ["--format", "tum", "--gt", "{GT_T}", "--est", "{EMPTY}"],
    msg=r"evaluate: .*empty\.png: holds no poses")
add("v-est-outside-gt", V, ["--format", "tum", "--gt", "{GT_T}", "--est", "{C}/late.tum"],
    setup=[("text:5000 0 0 0 0 0 0 1\n5001 1 0 0 0 0 0 1\n", "{C}/late.tum")],
    msg=r"evaluate: .*late\.tum: none of its 2 poses lies in the ground truth's time span")
add("v-plot-under-file", V, ["--gt", "{GT_K}", "--est", "{EST_K}", "--plot", "{C}/f/e.svg"],
    msg=r"its folder .*f is not a folder", **UNDER_FILE)
add("f-out-empty", F, ["--trials", "200", "--out", ""], msg=r"cfar_curves: --out: empty")
add("f-out-under-file", F, ["--trials", "200", "--out", "{C}/f/curves"],
    msg=r"cfar_curves: --out .*f/curves: cannot create the folder", **UNDER_FILE)
add("s-scene-folder", S, ["--scene", "{EMPTYDIR}", "--out", "{C}/s"],
    msg=r"simulate: --scene .*emptydir: is a folder; expected a scene JSON file", absent=["{C}/s"])
add("s-out-under-file", S, SC + ["--frames", "1", "--out", "{C}/f/s"],
    msg=r"simulate: --out .*f/s: cannot create the folder", **UNDER_FILE)
add("m-out-under-file", M, ["--dataset", "sim-F2-short", "--out", "{C}/f/cmp", "--quiet",
                            "--extractors", "kstrong", "--max-frames", "2", "--no-odometry"],
    msg=r"compare_extractors: --out .*f/cmp: cannot create the folder", **UNDER_FILE)
add("m-out-in-dataset", M, ["--dataset", "oxford:{OX}", "--out", "{OX}/radar", "--quiet",
                            "--extractors", "kstrong", "--max-frames", "2", "--no-odometry"],
    msg=r"compare_extractors: --out .*radar/report\.md: is inside the input folder .*oxford_tiny \(--dataset\)",
    before="lost")
add("m-threads-huge", M, MS + ["--threads", "99999999"], msg=r"--threads: '99999999' is above",
    absent=["{C}/cmp"])
for i, (opt, value, pattern) in enumerate([
        ("--time", "-1", NEG), ("--time", "1e3", r"is not a whole number"),
        ("--time", "9999999", r"is above the upper bound 525600"),
        ("--mem", "abc", r"is not a whole number"), ("--mem", "-5", NEG),
        ("--cpus-per-task", "0", RANGE), ("--cpus-per-task", "-1", NEG),
        ("--cpus-per-task", "1025", r"is above the upper bound 1024"),
        ("--units-per-task", "99999999999999999999999", r"is too large"),
]):
    add(f"m-slurm-{i}", M, ["--dataset", "sim-F2-short", "--slurm", "{C}/s", opt, value],
        msg=r"compare_extractors: " + opt + r": '" + re_escape(value) + r"' .*" + pattern,
        absent=["{C}/s"])
add("m-slurm-stage-neg", M, ["--slurm-task", "{C}", "--slurm-stage", "-1"],
    msg=r"--slurm-stage: '-1' " + NEG)
Q = "quickstart"
add("q-ok", Q, [], rc=0, msg=r"CA-CFAR \(paper F2\): [0-9]+ points")
add("q-ok-real", Q, ["{S0}"], rc=0, msg=r"CA-CFAR \(paper F2\): [0-9]+ points")
for name, key, pattern in [("missing", "{C}/nope.png", r"nope\.png: "),
                           ("text", "{TEXTPNG}", r"text\.png: not a PNG"),
                           ("truncated", "{TRUNC}", r"truncated\.png: "),
                           ("folder", "{EMPTYDIR}", r"emptydir: not a regular file"),
                           ("16bit", "{G16}", r"g16\.png: 16-bit PNG")]:
    add(f"q-{name}", Q, [key], msg=r"quickstart: .*" + pattern, before="crash")
add("q-two-scans", Q, ["{RING}", "{RING}"], msg=r"quickstart: takes one scan .* got 2 arguments")
for program in ("custom_cfar", "custom_extractor"):
    add(f"{program}-ok", program, [], rc=0, msg=r"(OK|ok  )")
    add(f"{program}-args", program, ["--help"], rc=2,
        msg=program + r": takes no arguments \(got '--help'\)", before="silent")
