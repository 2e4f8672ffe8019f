#!/usr/bin/python3
"""Compares frame-to-frame transforms on oxford_tiny: the ground truth, the dense check
(oxford_dense_registration.py) and the project's odometry (a TUM file from examples/odometry).
Prints the mean errors against the ground truth, a per-pair table, and how smooth each
estimate's speed is (steps per interval, implied accelerations, residual about a polynomial).
See docs/oxford_ground_truth.md. Needs Debian's python3-numpy.

  python3 scripts/analysis/oxford_compare.py --dense out/analysis/oxford_dense.json \
      --tum out/oxford_kstrong.tum
"""
import argparse
import csv
import glob
import json
import os
import sys

import numpy as np

from se2 import compose, inverse

ap = argparse.ArgumentParser()
ap.add_argument('--dense', required=True, help='JSON written by oxford_dense_registration.py')
ap.add_argument('--tum', required=True, help="the project's odometry output (TUM rows)")
args = ap.parse_args()

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
data = os.path.join(os.environ.get('RADAR_EXTRACT_DATA', os.path.join(os.path.dirname(root), 'shared', 'data')),
                    'oxford_tiny')
if not os.path.isdir(os.path.join(data, 'radar')):
    sys.exit(f'no Oxford data at {data} (set RADAR_EXTRACT_DATA)')


def error(truth, estimate):  # translation [m] and |heading| [deg] of truth^-1 estimate
    e = compose(inverse(truth), estimate)
    return np.hypot(e[0], e[1]), abs(np.degrees(e[2]))


stamps = [int(os.path.basename(f)[:-4]) for f in sorted(glob.glob(os.path.join(data, 'radar', '*.png')))]
by_source = {int(r['source_radar_timestamp']): r for r in csv.DictReader(open(os.path.join(data, 'gt', 'radar_odometry.csv')))}
# Each row is the later scan's pose in the earlier scan's frame (join on the radar stamps).
gt = np.array([[float(by_source[stamps[k + 1]][c]) for c in ('x', 'y', 'yaw')] for k in range(len(stamps) - 1)])
dense_final = json.load(open(args.dense))['final']
dense = np.array([dense_final[f'{k}-{k + 1}'] for k in range(len(stamps) - 1)])
poses = []
for line in open(args.tum):
    v = line.split()
    if len(v) >= 8 and not line.startswith('#'):
        poses.append(np.array([float(v[1]), float(v[2]), 2.0 * np.arctan2(float(v[6]), float(v[7]))]))
project = np.array([compose(inverse(poses[i]), poses[i + 1]) for i in range(len(poses) - 1)])
if len(project) != len(gt):
    sys.exit(f'{args.tum}: {len(poses)} poses, expected {len(stamps)}')
tau = np.array(stamps) * 1e-6
dts = np.diff(tau)
sets = (('ground truth', gt), ('dense', dense), ('project', project))

for name, x in sets[1:]:
    e = np.array([error(g, q) for g, q in zip(gt, x)])
    print(f'{name:8s} vs ground truth: mean {100 * e[:, 0].mean():.2f} cm / {e[:, 1].mean():.3f} deg')
e = np.array([error(d, p) for d, p in zip(dense, project)])
print(f'project vs dense:        mean {100 * e[:, 0].mean():.2f} cm / {e[:, 1].mean():.3f} deg')

print('\n| pair | ground truth x y [m] yaw [deg] | dense | project | dense - GT [cm / deg] | project - GT |')
print('|---|---|---|---|---|---|')
for k, (g, d, p) in enumerate(zip(gt, dense, project)):
    ed, ep = error(g, d), error(g, p)
    cells = [f'{v[0]:.3f} {v[1]:+.3f} {np.degrees(v[2]):+.3f}' for v in (g, d, p)]
    print(f'| {k}-{k + 1} | ' + ' | '.join(cells) + f' | {100 * ed[0]:.1f} / {ed[1]:.3f} | {100 * ep[0]:.1f} / {ep[1]:.3f} |')

print('\nspeed per interval [m/s], implied acceleration [m/s^2], step residual about a cubic in time [cm]')
mids = tau[:-1] + dts / 2 - tau[0]
for name, x in sets:
    speed = np.hypot(x[:, 0], x[:, 1]) / dts
    accel = np.diff(speed) / np.diff(mids)
    step = speed * 0.25  # per 0.25 s, so unequal intervals do not look like roughness
    residual = step - np.polyval(np.polyfit(mids, step, 3), mids)
    rms = np.sqrt((residual ** 2).sum() / (len(residual) - 4))
    print(f'{name:12s} v ' + ' '.join(f'{v:.2f}' for v in speed))
    print(f'{name:12s} a ' + ' '.join(f'{v:+.2f}' for v in accel) + f'   residual rms {100 * rms:.1f} cm')
