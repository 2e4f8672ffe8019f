# SPDX-License-Identifier: BSD-3-Clause
"""The Python examples refuse a careless user's input with one line naming the option or the
file (no traceback, no output under another name), before any work."""
import pathlib
import subprocess
import sys

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python"


def run(script, *args, cwd=None):
    return subprocess.run([sys.executable, str(EXAMPLES / script), *args], capture_output=True,
                          text=True, timeout=60, cwd=cwd)


def test_odometry_sim_refuses_a_negative_frame_count():
    r = run("odometry_sim.py", "--frames", "-1")
    assert r.returncode == 2
    assert "argument --frames: '-1' is not a whole number >= 0" in r.stderr
    assert "Traceback" not in r.stderr


def test_odometry_sim_names_an_unknown_dataset_without_a_traceback():
    r = run("odometry_sim.py", "--dataset", "sim-F9")
    assert r.returncode == 1
    assert r.stderr.startswith("odometry_sim.py: ") and "unknown simulated dataset 'sim-F9'" in r.stderr
    assert "Traceback" not in r.stderr


def test_plot_extractors_refuses_a_folder_as_out_and_writes_nothing_beside_it(tmp_path):
    folder = tmp_path / "figures"
    folder.mkdir()
    r = run("plot_extractors.py", "--out", str(folder))
    assert r.returncode == 2
    assert f"--out {folder}: is a folder; expected a file name" in r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["figures"]  # no figures.png


def test_plot_extractors_names_a_missing_scan(tmp_path):
    r = run("plot_extractors.py", str(tmp_path / "nope.png"), "--out", str(tmp_path / "p.png"))
    assert r.returncode == 1
    assert r.stderr.startswith("plot_extractors.py: ") and "nope.png: file not found" in r.stderr
    assert not (tmp_path / "p.png").exists()
