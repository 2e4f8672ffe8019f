# SPDX-License-Identifier: BSD-3-Clause
"""extractors(), Extractor and extract(): equality with the `extract` program, bad input, GIL."""
import subprocess
import threading
import time

import numpy as np
import pytest

import radar_extract as rx
from conftest import program

NAMES = ["ca", "cago", "caso", "is", "vi", "os", "tm", "msca", "bfar", "kstrong", "cen2018",
         "cen2019", "cfear"]


def as_csv_rows(points):
    """The `extract` program's CSV rows: sorted by (azimuth, range), its number formats."""
    order = np.lexsort((points["range_m"], points["azimuth_index"]))
    return [f"{p['azimuth_index']},{p['timestamp_us']},{p['range_m']:.6f},{p['azimuth_rad']:.9f},"
            f"{p['x_m']:.6f},{p['y_m']:.6f},{float(p['intensity']):.3f}"
            for p in points[order]]


def test_listing_has_the_13_with_parameters_and_presets():
    listing = rx.extractors()
    assert list(listing) == NAMES
    assert listing["cfear"]["parameters"].keys() >= {"k", "z_min", "r", "f", "fidelity"}
    assert listing["os"]["presets"]["paper-F2"]["fidelity"] == "as_coded"
    assert set(listing["ca"]["presets"]) == {"paper-F1", "paper-F2", "defaults"}
    assert rx.Extractor("os", preset="paper-F1", k=7).parameters["k"] == "7"


@pytest.mark.parametrize("preset", ["paper-F1", "paper-F2"])
@pytest.mark.parametrize("name", NAMES)
def test_extract_equals_the_extract_program_on_a_real_oxford_scan(name, preset, oxford_scan_path,
                                                                   tmp_path):
    csv = tmp_path / f"{name}.csv"
    subprocess.run([program("extract"), "--extractor", name, "--preset", preset, "--out", str(csv),
                    str(oxford_scan_path)], check=True, capture_output=True)
    expected = csv.read_text().splitlines()
    assert expected[0] == "azimuth_index,timestamp_us,range_m,azimuth_rad,x_m,y_m,intensity"
    points = rx.extract(rx.read_navtech_png(oxford_scan_path), name, preset=preset)
    assert len(points) > 0
    assert as_csv_rows(points) == expected[1:]


def test_points_are_a_structured_array_owned_without_copy(oxford_scan_path):
    scan = rx.read_navtech_png(oxford_scan_path)
    points = rx.extract(scan, "kstrong", preset="paper-F1")
    assert points.dtype == rx.point_dtype
    assert points.dtype.names == ("azimuth_index", "timestamp_us", "range_m", "azimuth_rad",
                                  "x_m", "y_m", "intensity")
    assert points.dtype.itemsize == 48 and not points.flags.owndata  # the C++ vector, moved
    np.testing.assert_allclose(points["x_m"], points["range_m"] * np.cos(points["azimuth_rad"]))
    np.testing.assert_array_equal(points["timestamp_us"],
                                  scan.timestamps_us[points["azimuth_index"]])
    again = rx.Extractor("kstrong", preset="paper-F1")(scan)
    assert again.tobytes() == points.tobytes()


def test_keyword_parameters_and_fidelity():
    bins = np.full((4, 400), 10, dtype=np.uint8)
    bins[:, 100] = bins[:, 300] = 250
    scan = rx.Scan(bins, range_resolution=0.1)
    assert len(rx.extract(scan, "kstrong", k=1, z_min=0.5)) == 4
    assert len(rx.extract(scan, "kstrong", k=2, z_min=0.5)) == 8
    assert len(rx.extract(scan, "kstrong", k=np.int64(2), z_min=np.float32(0.5), max_range=20.0)) == 4
    paper = rx.Extractor("ca", preset="paper-F2", fidelity="paper")
    assert paper.parameters["fidelity"] == "paper"
    assert rx.Extractor("ca", preset="paper-F2").parameters["fidelity"] == "as_coded"


@pytest.mark.parametrize("call, message", [
    (lambda s: rx.extract(s, "cfar"),
     "extractor 'cfar': unknown; valid names: ca, cago, caso, is, vi, os, tm, msca, bfar, "
     "kstrong, cen2018, cen2019, cfear"),
    (lambda s: rx.extract(s, "cfear", radius=1),
     "cfear.radius: unknown parameter; valid parameters of cfear: k, z_min, r, f"),
    (lambda s: rx.extract(s, "os", k="x"), "os.k: 'x' is not a whole number"),
    (lambda s: rx.extract(s, "os", k=-3), "os.k: '-3' is negative"),
    (lambda s: rx.extract(s, "ca", preset="paper-F3"),
     "preset 'paper-F3': unknown; valid presets: paper-F1, paper-F2, defaults"),
    (lambda s: rx.extract(s, "ca", fidelity="exact"), "ca.fidelity"),
    (lambda s: rx.Extractor("kstrong", z_min=float("nan")), "kstrong.z_min"),
])
def test_bad_names_and_values_raise_the_registry_message(call, message):
    scan = rx.Scan(np.zeros((4, 50), dtype=np.uint8), range_resolution=0.1)
    with pytest.raises(ValueError) as caught:
        call(scan)
    assert message in str(caught.value)


def test_unsupported_parameter_types_raise_type_error():
    scan = rx.Scan(np.zeros((4, 50), dtype=np.uint8), range_resolution=0.1)
    with pytest.raises(TypeError, match="parameter 'k'"):
        rx.extract(scan, "kstrong", k=[1, 2])


def test_the_gil_is_released_during_extraction():
    # A worker thread runs one long extraction. Were the GIL held in C++, this thread could not
    # run a single Python line meanwhile: its longest pause would span the whole call.
    rng = np.random.default_rng(3)
    scan = rx.Scan(rng.integers(0, 256, size=(3000, 3768), dtype=np.uint8), range_resolution=0.0432)
    extractor = rx.Extractor("cen2019", preset="paper-F1")
    timing = {}

    def work():
        start = time.perf_counter()
        extractor(scan)
        timing["call"] = time.perf_counter() - start

    worker = threading.Thread(target=work)
    last = time.perf_counter()
    longest = 0.0
    worker.start()
    while worker.is_alive():
        now = time.perf_counter()
        longest = max(longest, now - last)
        last = now
    worker.join()
    assert timing["call"] > 0.2, f"the call took only {timing['call']:.3f} s: make it longer"
    assert longest < 0.5 * timing["call"], (
        f"this thread stalled {longest:.3f} s of a {timing['call']:.3f} s C++ call")
