# SPDX-License-Identifier: BSD-3-Clause
"""simulate() and Odometry: ground truth, determinism, equality with the `odometry` program."""
import subprocess

import numpy as np
import pytest

import radar_extract as rx
from conftest import program

FRAMES = 12


def test_simulate_gives_scans_with_ground_truth():
    assert "sim-F2-short" in rx.datasets()
    seq = rx.simulate("sim-F2-short", sequence="sim-F2-short-test-0", frames=3)
    assert len(seq) == 3 and seq.name == "sim-F2-short-test-0"
    first, again = seq[1], seq[1]
    assert again.scan.bins.tobytes() == first.scan.bins.tobytes()  # the same k, the same bytes
    assert first.scan.bins.shape == (400, 3360)
    assert first.scan.timestamp_us == first.timestamp_us
    pose = first.pose
    assert pose.shape == (3, 3) and np.allclose(pose[2], [0, 0, 1])
    np.testing.assert_allclose(first.pose4[:2, 3], pose[:2, 2])
    assert first.velocity[0] > 0.0
    assert first.azimuth_poses.shape == (400, 3)
    assert [s.index for s in seq] == [0, 1, 2]
    assert seq[-1].index == 2
    with pytest.raises(IndexError):
        seq[3]
    with pytest.raises(ValueError, match="unknown simulated dataset 'sim-F9'"):
        rx.simulate("sim-F9")
    with pytest.raises(ValueError, match="sequence '7'"):
        rx.simulate("sim-F2-short", 7)


def test_odometry_equals_the_odometry_program_and_follows_ground_truth(tmp_path):
    seq = rx.simulate("sim-F2-short", 1, frames=FRAMES)  # the program's first testing sequence
    odo = rx.Odometry("kstrong", preset="paper-F2")
    results, truth = [], []
    for frame in seq:
        results.append(odo.step(frame.scan))
        truth.append(frame.pose)
    assert len(odo) == FRAMES
    assert results[0].flags == ["first_scan"] and results[0].status == 1
    np.testing.assert_allclose(results[0].pose, np.eye(3), atol=1e-12)
    assert all(r.points_used > 100 for r in results)
    assert results[-1].times_ms["total"] >= results[-1].times_ms["extract"] > 0.0
    times, poses = odo.trajectory()
    assert times.dtype == np.int64 and poses.shape == (FRAMES, 4, 4)
    np.testing.assert_array_equal(times, [r.timestamp_us for r in results])
    np.testing.assert_allclose(odo.trajectory(planar=True)[1][-1], results[-1].pose)
    # Against the ground truth in the first scan's frame (the drive starts from rest).
    gt = np.linalg.inv(truth[0]) @ np.array(truth)
    travelled = np.linalg.norm(gt[-1][:2, 2])
    assert travelled > 4.0
    error = np.linalg.norm(poses[-1][:2, 3] - gt[-1][:2, 2])
    # A sanity bound only (the binding's correctness is the equality with the program below):
    # 5 % over the first 12 scans from rest, as sim-F2's clutter field and vehicle returns
    # leave 3.2 % there (0.20 m after 6.2 m).
    assert error < 0.05 * travelled, f"{error:.3f} m off after {travelled:.1f} m"
    # The C++ program on the same sequence and settings writes the same poses.
    out = tmp_path / "sim.kitti"
    subprocess.run([program("odometry"), "--dataset", "sim-F2-short", "--extractor", "kstrong",
                    "--preset", "paper-F2", "--param", f"sim.max_frames={FRAMES}", "--format",
                    "kitti", "--out", str(out), "--quiet"], check=True, capture_output=True)
    np.testing.assert_allclose(rx.read_kitti_poses(out), poses, rtol=0, atol=1e-6)


def test_odometry_settings_and_bad_input():
    odo = rx.Odometry("cfear", preset="paper-F1", extractor_params={"k": 8},
                      motion_compensation=False, max_iterations=5, loss="huber")
    assert odo.extractor == "cfear"
    assert "voxel_size_m" in rx.odometry_settings()
    with pytest.raises(ValueError, match="odometry parameter 'voxel': unknown; valid: voxel_size_m"):
        rx.Odometry("kstrong", voxel=1.0)
    with pytest.raises(ValueError, match="odometry parameter 'loss': valid: l2, cauchy, huber"):
        rx.Odometry("kstrong", loss="tukey")
    with pytest.raises(ValueError, match="kstrong.r: unknown parameter"):
        rx.Odometry("kstrong", extractor_params={"r": 1.0})
    # The range is checked as the keyword is read, naming the keyword (the same range the
    # C++ settings' validate() checks).
    with pytest.raises(ValueError, match=r"odometry parameter 'voxel_size_m': '-1.0' is out of range \(allowed: a number in \[0.01, 100\]\)"):
        rx.Odometry("kstrong", voxel_size_m=-1.0)
