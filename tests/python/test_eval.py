# SPDX-License-Identifier: BSD-3-Clause
"""kitti_errors / pyboreas_errors: the KITTI devkit's own output, the `evaluate` program, and a
plain numpy port of pyboreas' calc_sequence_errors."""
import re
import subprocess

import numpy as np
import pytest

import radar_extract as rx
from conftest import data_file, program

KITTI = "kitti_reference"


def kitti_poses(relative):
    """A KITTI pose file read with numpy alone (12 values per row -> 4x4)."""
    rows = np.loadtxt(data_file(f"{KITTI}/{relative}")).reshape(-1, 3, 4)
    poses = np.tile(np.eye(4), (len(rows), 1, 1))
    poses[:, :3, :] = rows
    return poses


def devkit_stats(name):
    text = data_file(f"{KITTI}/results/{name}/stats.txt").read_text()
    t, r = (float(v) for v in re.findall(r"Error: ([0-9.]+)", text))
    return t, r


@pytest.mark.parametrize("name", ["leo09", "hz1_09", "gt09"])
def test_kitti_errors_reproduce_the_devkit(name):
    gt = kitti_poses("ground_truth/poses/09.txt")
    est = gt if name == "gt09" else kitti_poses(f"results/{name}/data/09.txt")
    result = rx.kitti_errors(gt, est)
    t, r = devkit_stats(name)
    assert abs(result.translation_error - t) <= 5.01e-7
    assert abs(result.rotation_error - r) <= 5.01e-7
    if name == "gt09":
        return
    # Every segment row of the devkit's errors/09.txt (6 decimals).
    rows = np.loadtxt(data_file(f"{KITTI}/results/{name}/errors/09.txt"))
    segments = result.segments
    assert len(segments) == len(rows)
    np.testing.assert_array_equal(segments["first_frame"], rows[:, 0])
    np.testing.assert_allclose(segments["rotation_per_m"], rows[:, 1], rtol=0, atol=5.01e-7)
    np.testing.assert_allclose(segments["translation_per_m"], rows[:, 2], rtol=0, atol=5.01e-7)
    np.testing.assert_allclose(segments["length_m"], rows[:, 3], rtol=0, atol=5.01e-7)
    np.testing.assert_allclose(segments["speed_mps"], rows[:, 4], rtol=0, atol=5.01e-6)


def test_kitti_errors_print_what_the_evaluate_program_prints():
    gt_file = data_file(f"{KITTI}/ground_truth/poses/09.txt")
    est_file = data_file(f"{KITTI}/results/leo09/data/09.txt")
    for flags in ([], ["--planar"], ["--double", "--step", "5"]):
        out = subprocess.run([program("evaluate"), "--gt", str(gt_file), "--est", str(est_file),
                              "--format", "kitti", *flags], check=True, capture_output=True,
                             text=True).stdout
        result = rx.kitti_errors(rx.read_kitti_poses(gt_file), rx.read_kitti_poses(est_file),
                                 planar="--planar" in flags,
                                 arithmetic="double" if "--double" in flags else "devkit",
                                 step=5 if "--step" in flags else 10)
        assert f"segments: {len(result.segments)}\n" in out
        assert (f"t_err:    {result.translation_percent:.6f} %   "
                f"(mean t_err/L = {result.translation_error:.6f})") in out
        assert f"r_err:    {result.rotation_deg_per_m:.6f} deg/m" in out
        assert f", {result.rotation_error:.6f} rad/m)" in out
        for b in result.by_length():
            assert (f"| {b['length_m']:.0f} | {b['segments']} | {100 * b['translation_error']:.4f} "
                    f"|") in out


def pyboreas_reference(gt, est, step, lengths=(100, 200, 300, 400, 500, 600, 700, 800)):
    """pyboreas.utils.odometry.calc_sequence_errors (3D), ported plainly to numpy: poses
    T_k_world, rigid inverses (get_inverse_tf: transposition), E = dG inv(dE), double
    arithmetic, mean over segments."""
    def inv(t):
        out = np.tile(np.eye(4), (len(t), 1, 1)) if t.ndim == 3 else np.eye(4)
        rt = np.swapaxes(t[..., :3, :3], -1, -2)
        out[..., :3, :3] = rt
        out[..., :3, 3] = -(rt @ t[..., :3, 3:])[..., 0]
        return out

    gt_vi = inv(gt)
    est_vi = inv(est)
    steps = np.linalg.norm(np.diff(gt[:, :3, 3], axis=0), axis=1)
    dist = np.concatenate([[0.0], np.cumsum(steps)])
    t_errs, r_errs = [], []
    for first in range(0, len(gt), step):
        for length in lengths:
            beyond = np.nonzero(dist > dist[first] + length)[0]
            beyond = beyond[beyond >= first]
            if len(beyond) == 0:
                continue
            last = beyond[0]
            d_gt = gt_vi[last] @ inv(gt_vi[first])
            d_est = est_vi[last] @ inv(est_vi[first])
            e = d_gt @ inv(d_est)
            r_errs.append(np.arccos(np.clip(0.5 * (np.trace(e[:3, :3]) - 1.0), -1.0, 1.0)) / length)
            t_errs.append(np.linalg.norm(e[:3, 3]) / length)
    return np.mean(t_errs), np.mean(r_errs), len(t_errs)


def test_pyboreas_errors_match_a_numpy_port_of_pyboreas():
    gt = kitti_poses("ground_truth/poses/09.txt")
    est = kitti_poses("results/hz1_09/data/09.txt")
    t, r, n = pyboreas_reference(gt, est, step=10)
    spatial = rx.pyboreas_errors(gt, est, dimension="spatial")
    assert len(spatial.segments) == n
    assert spatial.translation_error == pytest.approx(t, rel=1e-9)
    assert spatial.rotation_error == pytest.approx(r, rel=1e-9)
    # The devkit procedure in double precision gives the same angle and norm (E inverted), up
    # to its general inverses of the not quite orthonormal KITTI rotations.
    double = rx.kitti_errors(gt, est, arithmetic="double")
    assert double.translation_error == pytest.approx(t, rel=1e-6)


def test_planar_pyboreas_on_planar_poses_equals_the_spatial_procedure():
    # On SE(2) poses the log/exp projection of the error is the identity map.
    rng = np.random.default_rng(5)
    n = 600
    heading = np.cumsum(rng.normal(0, 0.01, n))
    xy = np.cumsum(np.stack([np.cos(heading), np.sin(heading)], 1), axis=0)

    def planar(h, p):
        poses = np.tile(np.eye(4), (n, 1, 1))
        poses[:, 0, 0] = poses[:, 1, 1] = np.cos(h)
        poses[:, 1, 0], poses[:, 0, 1] = np.sin(h), -np.sin(h)
        poses[:, :2, 3] = p
        return poses

    gt = planar(heading, xy)
    est = planar(heading * 1.01, xy * 1.02)
    t, r, count = pyboreas_reference(gt, est, step=4)
    result = rx.pyboreas_errors(gt, est)
    assert len(result.segments) == count
    assert result.translation_error == pytest.approx(t, rel=1e-9)
    assert result.rotation_error == pytest.approx(r, rel=1e-9)


def test_bad_pose_arrays_raise_value_error():
    poses = np.tile(np.eye(4), (20, 1, 1))
    with pytest.raises(ValueError, match="ground truth has 20 poses but the estimate has 19"):
        rx.kitti_errors(poses, poses[:19])
    with pytest.raises(ValueError, match=r"shape \(N, 4, 4\) or \(N, 3, 4\)"):
        rx.kitti_errors(poses[:, :2, :], poses[:, :2, :])
    with pytest.raises(ValueError, match="step_frames must be at least 1"):
        rx.kitti_errors(poses, poses, step=0)
    bad = poses.copy()
    bad[3, 0, 3] = np.inf
    with pytest.raises(ValueError, match="pose 3 is not finite"):
        rx.pyboreas_errors(poses, bad)
    with pytest.raises(ValueError, match="arithmetic 'single': unknown"):
        rx.kitti_errors(poses, poses, arithmetic="single")
    assert rx.kitti_errors(poses, poses).empty
