# SPDX-License-Identifier: BSD-3-Clause
"""radar_extract.Scan and read_navtech_png: numpy views, construction from arrays, bad input."""
import gc
import struct
import zlib

import numpy as np
import pytest

import radar_extract as rx


def navtech_png_bytes(bins, times, encoders):
    """A Navtech polar PNG written by hand (zlib + struct): the independent reference layout."""
    rows = []
    for row, t, e in zip(bins, times, encoders):
        meta = struct.pack("<qHB", int(t), int(e), 255)
        rows.append(b"\x00" + meta + bytes(row))
    raw = zlib.compress(b"".join(rows))
    height, width = bins.shape[0], bins.shape[1] + 11

    def chunk(tag, payload):
        return struct.pack(">I", len(payload)) + tag + payload + struct.pack(
            ">I", zlib.crc32(tag + payload) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", raw) + chunk(b"IEND", b"")


def test_read_png_matches_a_hand_decoded_layout(tmp_path):
    rng = np.random.default_rng(7)
    bins = rng.integers(0, 256, size=(16, 3768), dtype=np.uint8)
    times = 1547131046353776 + 625 * np.arange(16)
    encoders = 14 * np.arange(16)
    path = tmp_path / "1547131046353776.png"
    path.write_bytes(navtech_png_bytes(bins, times, encoders))
    scan = rx.read_navtech_png(path)
    assert scan.bins.dtype == np.uint8 and scan.bins.shape == (16, 3768)
    np.testing.assert_array_equal(scan.bins, bins)
    np.testing.assert_array_equal(scan.timestamps_us, times)
    np.testing.assert_array_equal(scan.encoders, encoders)
    np.testing.assert_allclose(scan.azimuths_rad, encoders * 2 * np.pi / 5600, rtol=0, atol=1e-15)
    assert scan.range_resolution == pytest.approx(0.0432)
    assert scan.range_offset == 0.0
    assert scan.timestamp_us == 1547131046353776
    np.testing.assert_allclose(scan.ranges_m[:3], [0.0, 0.0432, 0.0864])
    # Forced layouts and overrides.
    boreas = rx.read_navtech_png(path, layout="boreas")
    assert boreas.range_offset == -0.31 and boreas.range_resolution == pytest.approx(0.0596)
    assert rx.read_navtech_png(path, range_resolution=0.1, range_offset=1.5).ranges_m[1] == 1.6


def test_bins_are_read_only_views_kept_alive_by_the_scan(oxford_scan_path):
    scan = rx.read_navtech_png(oxford_scan_path)
    a, b = scan.bins, scan.bins
    assert np.shares_memory(a, b), "bins must be a view, not a copy per access"
    assert not a.flags.writeable and not a.flags.owndata
    assert a.shape == (400, 3768)
    expected = int(a.astype(np.int64).sum())
    del scan, b
    gc.collect()
    assert int(a.astype(np.int64).sum()) == expected  # the view keeps the scan alive


def test_scan_from_numpy_views_the_arrays():
    bins = np.zeros((8, 100), dtype=np.uint8)
    bins[:, 50] = 200
    times = np.arange(8, dtype=np.int64) * 1000 + 5
    scan = rx.Scan(bins, range_resolution=0.5, timestamps_us=times, range_offset=0.25)
    assert scan.bins is bins and scan.timestamps_us is times
    assert scan.timestamp_us == 5
    np.testing.assert_allclose(scan.azimuths_rad, np.arange(8) * (5600 // 8) * 2 * np.pi / 5600)
    bins[3, 50] = 0  # the scan sees later writes: it is a view
    points = rx.extract(scan, "kstrong", k=1, z_min=0.1)
    assert sorted(points["azimuth_index"].tolist()) == [0, 1, 2, 4, 5, 6, 7]
    np.testing.assert_allclose(points["range_m"], 50 * 0.5 + 0.25)
    # A non-contiguous slice is copied once, then viewed.
    wide = np.zeros((8, 200), dtype=np.uint8)
    sliced = rx.Scan(wide[:, ::2], range_resolution=1.0)
    assert sliced.bins.flags.c_contiguous and sliced.bin_count == 100


def test_png_round_trip(tmp_path):
    bins = np.random.default_rng(1).integers(0, 256, size=(10, 3768), dtype=np.uint8)
    times = 1000 + 10 * np.arange(10)
    scan = rx.Scan(bins, range_resolution=0.0432, timestamps_us=times,
                   azimuths_rad=np.arange(10) * 14 * 2 * np.pi / 5600)
    path = tmp_path / "1000.png"
    scan.write_png(path)
    back = rx.read_navtech_png(path)
    np.testing.assert_array_equal(back.bins, bins)
    np.testing.assert_array_equal(back.timestamps_us, times)
    np.testing.assert_array_equal(back.encoders, 14 * np.arange(10))


def test_cartesian_image(oxford_scan_path):
    scan = rx.read_navtech_png(oxford_scan_path)
    img = scan.to_cartesian(extent_m=50.0, metres_per_pixel=0.5)
    assert img.dtype == np.uint8 and img.shape == (200, 200, 3)
    assert img.max() == 255 and img.min() == 0


@pytest.mark.parametrize("kwargs, message", [
    (dict(bins=np.zeros((4, 10), dtype=np.float32), range_resolution=0.1), "Scan.bins: must be uint8"),
    (dict(bins=np.zeros(10, dtype=np.uint8), range_resolution=0.1), "must be a 2-D array"),
    (dict(bins=np.zeros((4, 10), dtype=np.uint8), range_resolution=0.0), "range resolution must be a positive"),
    (dict(bins=np.zeros((4, 10), dtype=np.uint8), range_resolution=0.1,
          timestamps_us=np.array([3, 2, 1, 0])), "timestamps go backwards at azimuth 1"),
    (dict(bins=np.zeros((4, 10), dtype=np.uint8), range_resolution=0.1,
          timestamps_us=np.array([0.0, 1.0, 2.0, 3.0])), "timestamps_us: must hold integers"),
    (dict(bins=np.zeros((4, 10), dtype=np.uint8), range_resolution=0.1,
          azimuths_rad=np.zeros(3)), "azimuths_rad: must be a 1-D array with one entry per azimuth (4)"),
    (dict(bins=np.zeros((4, 10), dtype=np.uint8), range_resolution=0.1,
          azimuths_rad=np.array([0, np.nan, 0, 0])), "not finite at azimuth 1"),
])
def test_bad_scans_raise_value_error(kwargs, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        rx.Scan(**kwargs)


def test_bad_files_raise_value_error_naming_the_file(tmp_path):
    missing = tmp_path / "missing.png"
    with pytest.raises(ValueError, match="missing.png"):
        rx.read_navtech_png(missing)
    garbage = tmp_path / "garbage.png"
    garbage.write_bytes(b"not a png at all")
    with pytest.raises(rx.InputError, match="garbage.png"):
        rx.read_navtech_png(garbage)
    odd = tmp_path / "odd.png"
    odd.write_bytes(navtech_png_bytes(np.zeros((2, 500), np.uint8), [0, 1], [0, 14]))
    with pytest.raises(ValueError, match="odd.png: unknown Navtech layout with 500 range bins"):
        rx.read_navtech_png(odd)
    with pytest.raises(ValueError, match="layout 'radiate': unknown"):
        rx.read_navtech_png(odd, layout="radiate")
    assert issubclass(rx.InputError, ValueError)
