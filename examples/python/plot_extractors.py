#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""K-strongest and CA-CFAR points over the Cartesian image of one Oxford scan (matplotlib).

    PYTHONPATH=build/gcc/python python3 examples/python/plot_extractors.py [SCAN.png] --out plot.png

Without a scan argument it reads the first Oxford scan of ../shared/data (or
$RADAR_EXTRACT_DATA); when that is absent it uses a simulated Oxford-like scan instead.
"""
import argparse
import os
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402

import radar_extract as rx  # noqa: E402

EXTENT_M = 60.0
MPP = 0.15


def default_scan():
    data = os.environ.get("RADAR_EXTRACT_DATA") or os.environ.get("RADAR_EXTRACT_DEFAULT_DATA") \
        or pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "data"
    path = pathlib.Path(data) / "oxford_tiny" / "radar" / "1547131046353776.png"
    if path.exists():
        return rx.read_navtech_png(path), f"Oxford {path.stem}"
    print(f"{path} not found: using a simulated Oxford-like scan")
    return rx.simulate("sim-oxford", 0, frames=1)[0].scan, "simulated sim-oxford scan 0"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scan", nargs="?", help="a Navtech polar PNG")
    parser.add_argument("--out", default="plot_extractors.png", help="the figure (PNG)")
    args = parser.parse_args()
    # A bad --out fails before the work, naming it; matplotlib would add ".png" to a folder's
    # name and write beside it.
    out = pathlib.Path(args.out)
    if out.is_dir():
        parser.error(f"--out {args.out}: is a folder; expected a file name")
    if not out.resolve().parent.is_dir():
        parser.error(f"--out {args.out}: its folder {out.parent} does not exist or is not a folder")
    if not out.suffix:  # matplotlib would write OUT.png and this would say "wrote OUT"
        parser.error(f"--out {args.out}: give the format's suffix (plot.png, plot.svg)")
    try:
        scan, title = (rx.read_navtech_png(args.scan), args.scan) if args.scan else default_scan()
    except rx.InputError as e:  # names the file and the reason: no traceback needed
        sys.exit(f"{parser.prog}: {e}")

    image = scan.to_cartesian(extent_m=EXTENT_M, metres_per_pixel=MPP)
    half = image.shape[0] * MPP / 2.0  # the image spans +-half metres, +x up, +y right
    fig, axes = plt.subplots(1, 2, figsize=(12, 6.2), sharex=True, sharey=True)
    for ax, name, colour in zip(axes, ["kstrong", "ca"], ["tab:red", "tab:cyan"]):
        points = rx.extract(scan, name, preset="paper-F1")
        near = points[points["range_m"] < EXTENT_M]
        ax.imshow(image, extent=(-half, half, -half, half))
        ax.scatter(near["y_m"], near["x_m"], s=1.5, c=colour, linewidths=0)
        ax.set_title(f"{name} (paper-F1): {len(points)} points")
        ax.set_xlabel("y [m]")
    axes[0].set_ylabel("x (forward) [m]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
