#!/usr/bin/python3
"""Dense, motion-compensated scan-to-scan registration for oxford_tiny (an independent check of
the ground truth's frame-to-frame steps; see docs/oxford_ground_truth.md).

Needs Debian's python3-numpy, python3-scipy and python3-pil. Reads the data from
$RADAR_EXTRACT_DATA/oxford_tiny (default ../shared/data beside the repository).

Each scan is rendered as a de-skewed Cartesian power image (every pixel mapped back to the
azimuth that saw it, using the trajectory's pose at that azimuth's time), and consecutive
de-skewed images are registered rigidly by maximising their correlation (coarse grid search,
then Nelder-Mead).  The de-skew uses the current trajectory (Hermite interpolation of the chain
of frame-to-frame transforms with knot velocities from the neighbouring intervals), iterated to
a fixed point.
"""
import glob, json, os, sys, argparse
import numpy as np
from PIL import Image
from scipy import ndimage, optimize

from se2 import compose, inverse

ap = argparse.ArgumentParser()
ap.add_argument('--res', type=float, default=0.1)
ap.add_argument('--rmax', type=float, default=80.0)
ap.add_argument('--rmin', type=float, default=4.0)
ap.add_argument('--sigma', type=float, default=0.2)
ap.add_argument('--margin', type=float, default=10.0, help='bytes (half dB) above per-bin median')
ap.add_argument('--power', default='db', choices=['db', 'lin', 'bin'])
ap.add_argument('--iters', type=int, default=4)
ap.add_argument('--noskew', action='store_true')
ap.add_argument('--beta', type=float, default=0.0, help='Doppler range shift factor [s]')
ap.add_argument('--skip', type=int, default=1, help='register k with k+skip')
ap.add_argument('--order', type=int, default=1)
ap.add_argument('--init', default='')
ap.add_argument('--hp', type=float, default=0.0, help='DoG high-pass: subtract blur of this sigma [m]')
ap.add_argument('--opt', default='quad', choices=['quad', 'nm'])
ap.add_argument('--sub', type=int, default=2)
ap.add_argument('--smooth', type=int, default=-1, help='de-skew twist from a polynomial fit of this degree over all intervals')
ap.add_argument('--pairs', default='',
                help='A-B,C-D: register these scans directly (long baselines), de-skewed and '
                     'initialised by the chain of the --init run; no iterations')
ap.add_argument('--out', default='out/analysis/oxford_dense.json')
args = ap.parse_args()

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
D = os.path.join(os.environ.get('RADAR_EXTRACT_DATA', os.path.join(os.path.dirname(ROOT), 'shared', 'data')), 'oxford_tiny')
if not os.path.isdir(os.path.join(D, 'radar')):
    sys.exit(f'no Oxford data at {D} (set RADAR_EXTRACT_DATA)')
RES_R = 0.0432
files = sorted(glob.glob(D + '/radar/*.png'))


def load(f):
    a = np.array(Image.open(f))
    ts = a[:, :8].copy().view(np.int64).ravel()
    enc = a[:, 8:10].copy().view(np.uint16).ravel().astype(float)
    e = enc.copy()
    e[e < e[0]] += 5600
    c = np.polyfit(e, ts.astype(float) - ts[0], 1)  # time vs unwrapped encoder, smooth
    p = a[:, 11:].astype(np.float32)
    return dict(t0=int(ts[0]), enc0=enc[0], tfit=c, p=p)


scans = [load(f) for f in files]
N = len(scans)
tau = np.array([s['t0'] for s in scans], dtype=float) * 1e-6  # seconds
period = np.array([s['tfit'][0] * 5600 * 1e-6 for s in scans])

# weights in polar
for s in scans:
    p = s['p']
    floor = np.median(p, axis=0, keepdims=True)
    w = np.maximum(0.0, p - floor - args.margin)
    nb = p.shape[1]
    r = (np.arange(nb) + 0.5) * RES_R
    w[:, (r < args.rmin) | (r > args.rmax + 2)] = 0
    if args.power == 'lin':
        w = np.where(w > 0, 10 ** ((p - floor) / 20.0) - 1, 0)  # half dB -> power/10
        w = w / np.percentile(w[w > 0], 99)
        w = np.minimum(w, 1.0)
    elif args.power == 'bin':
        w = (w > 0).astype(np.float32)
    s['w'] = w.astype(np.float32)


# ---------------- SE(2) ----------------
def exp2(x):
    rx, ry, ph = x
    if abs(ph) < 1e-9:
        A, B = 1.0, 0.0
    else:
        A, B = np.sin(ph) / ph, (1 - np.cos(ph)) / ph
    return np.array([A * rx - B * ry, B * rx + A * ry, ph])


def log2(T):
    x, y, ph = T
    if abs(ph) < 1e-9:
        return np.array([x, y, ph])
    a = (ph / 2) / np.tan(ph / 2)
    b = ph / 2
    return np.array([a * x + b * y, -b * x + a * y, ph])


def exp2v(X):  # vectorised, X (n,3)
    ph = X[:, 2]
    small = np.abs(ph) < 1e-9
    phs = np.where(small, 1.0, ph)
    A = np.where(small, 1.0, np.sin(phs) / phs)
    B = np.where(small, 0.0, (1 - np.cos(phs)) / phs)
    return np.stack([A * X[:, 0] - B * X[:, 1], B * X[:, 0] + A * X[:, 1], ph], axis=1)


# ---------------- trajectory ----------------
def knot_velocities(xi, dts):
    """xi[j] = log(T_{j,j+1}) for j = 0..N-2; mean twist u_j = xi_j / dt_j at mid-interval.
    Knot velocity by linear interpolation / extrapolation of u over the mid times."""
    u = np.array([x / d for x, d in zip(xi, dts)])
    mids = np.array([tau[j] + dts[j] / 2 for j in range(len(xi))])
    V = np.zeros((N + 1, 3))
    tk = list(tau) + [tau[-1] + period[-1]]
    if args.smooth >= 0:
        for c in range(3):
            V[:, c] = np.polyval(np.polyfit(mids - tau[0], u[:, c], args.smooth), np.array(tk) - tau[0])
        return V
    for k, t in enumerate(tk):
        j = np.searchsorted(mids, t) - 1
        j = min(max(j, 0), len(mids) - 2)
        f = (t - mids[j]) / (mids[j + 1] - mids[j])
        V[k] = u[j] + f * (u[j + 1] - u[j])
    return V


def within_scan_pose(k, xi, V, dts_ext, s):
    """Pose (x,y,yaw) at fraction s of [tau_k, tau_k+1] relative to tau_k (Hermite in the
    Lie algebra)."""
    D_ = dts_ext[k]
    if args.smooth >= 0:
        X = 0.5 * D_ * (V[k] + V[k + 1])
    elif k < len(xi):
        X = xi[k]
    else:  # last scan: extrapolate at the knot velocity
        X = V[k] * D_ + 0.5 * (V[k + 1] - V[k]) * D_
    s = s[:, None]
    h10 = s**3 - 2 * s**2 + s
    h01 = -2 * s**3 + 3 * s**2
    h11 = s**3 - s**2
    Xi = h10 * (D_ * V[k])[None] + h01 * X[None] + h11 * (D_ * V[k + 1])[None]
    return exp2v(Xi)


# ---------------- rendering ----------------
half = args.rmax
n = int(round(2 * half / args.res))
grid = (np.arange(n) - n / 2 + 0.5) * args.res
GX, GY = np.meshgrid(grid, grid, indexing='ij')
GR = np.hypot(GX, GY)
inside = (GR >= args.rmin) & (GR <= args.rmax)
PX, PY = GX[inside], GY[inside]


def render(k, xi, V, dts_ext, skew=True):
    s = scans[k]
    w = s['w']
    na, nb = w.shape
    nfine = 4000
    # fine azimuth-index grid -> time fraction -> pose
    idx_f = np.arange(nfine) * (na / nfine)
    enc_f = s['enc0'] + 14.0 * idx_f
    t_f = np.polyval(s['tfit'], enc_f) * 1e-6  # seconds after tau_k
    sfrac = t_f / dts_ext[k]
    if skew:
        P = within_scan_pose(k, xi, V, dts_ext, sfrac)
    else:
        P = np.zeros((nfine, 3))
    vel = None
    if args.beta != 0.0:
        # sensor-frame translational velocity at each fine sample (body twist approx)
        vk, vk1 = V[k], V[k + 1]
        vel = vk[None, :2] + sfrac[:, None] * (vk1 - vk)[None, :2]
    x, y = PX.copy(), PY.copy()
    ia = None
    for it in range(4):
        if ia is None:
            xs, ys = x, y
        else:
            j = np.clip(np.round(ia / na * nfine).astype(int), 0, nfine - 1)
            Pj = P[j]
            c, sn = np.cos(Pj[:, 2]), np.sin(Pj[:, 2])
            dx, dy = x - Pj[:, 0], y - Pj[:, 1]
            xs, ys = c * dx + sn * dy, -sn * dx + c * dy
        th = np.mod(np.arctan2(ys, xs), 2 * np.pi)
        ia = np.mod((th * 5600 / (2 * np.pi) - s['enc0']) / 14.0, na)
    rr = np.hypot(xs, ys)
    if vel is not None:
        j = np.clip(np.round(ia / na * nfine).astype(int), 0, nfine - 1)
        vr = (vel[j, 0] * xs + vel[j, 1] * ys) / rr
        rr = rr + args.beta * vr  # measured range = true + beta*v_r (sign tested by flag)
    rb = rr / RES_R - 0.5
    # bilinear in (azimuth with wrap, range)
    a0 = np.floor(ia).astype(int)
    fa = ia - a0
    a1 = (a0 + 1) % na
    a0 = a0 % na
    r0 = np.clip(np.floor(rb).astype(int), 0, nb - 2)
    fr = np.clip(rb - r0, 0, 1)
    val = ((1 - fa) * ((1 - fr) * w[a0, r0] + fr * w[a0, r0 + 1]) +
           fa * ((1 - fr) * w[a1, r0] + fr * w[a1, r0 + 1]))
    img = np.zeros((n, n), np.float32)
    img[inside] = val
    if args.sigma > 0:
        img = ndimage.gaussian_filter(img, args.sigma / args.res)
    if args.hp > 0:
        img = img - ndimage.gaussian_filter(img, args.hp / args.res)
    return img


def support(img):
    m = np.abs(img) > 1e-3 * np.abs(img).max()
    ii, jj = np.nonzero(m)
    return np.stack([grid[ii], grid[jj]], 1), img[ii, jj]


def sample(img, X):
    u = (X[:, 0] - grid[0]) / args.res
    v = (X[:, 1] - grid[0]) / args.res
    return ndimage.map_coordinates(img, [u, v], order=args.order, mode='constant', cval=0.0)


def transform(T, X):
    c, s = np.cos(T[2]), np.sin(T[2])
    return np.stack([T[0] + c * X[:, 0] - s * X[:, 1], T[1] + s * X[:, 0] + c * X[:, 1]], 1)


def score(T, IA, IB, SA, SB):
    # T = pose of B in A's frame: x_A = T x_B
    XA, wA = SA
    XB, wB = SB
    Ti = inverse(T)
    return float(np.dot(wA, sample(IB, transform(Ti, XA))) + np.dot(wB, sample(IA, transform(T, XB))))


def subsample(S, step):
    return (S[0][::step], S[1][::step])


def register(IA, IB, T0, coarse=True):
    SA, SB = support(IA), support(IB)
    if coarse:
        # coarse grid on blurred, subsampled images
        IAc = ndimage.gaussian_filter(IA, 1.0 / args.res)
        IBc = ndimage.gaussian_filter(IB, 1.0 / args.res)
        SAc, SBc = subsample(support(IAc), 20), subsample(support(IBc), 20)
        best = None
        for dx in np.arange(-1.5, 1.51, 0.25):
            for dy in np.arange(-0.5, 0.51, 0.25):
                for dp in np.arange(-0.03, 0.031, 0.01):
                    T = T0 + np.array([dx, dy, dp])
                    v = score(T, IAc, IBc, SAc, SBc)
                    if best is None or v > best[0]:
                        best = (v, T)
        T0 = best[1]
        # medium
        IAm = ndimage.gaussian_filter(IA, 0.4 / args.res)
        IBm = ndimage.gaussian_filter(IB, 0.4 / args.res)
        SAm, SBm = subsample(support(IAm), 5), subsample(support(IBm), 5)
        r = optimize.minimize(lambda T: -score(T, IAm, IBm, SAm, SBm), T0, method='Nelder-Mead',
                              options=dict(xatol=1e-3, fatol=1e-9, initial_simplex=T0 + np.vstack([np.zeros(3), np.diag([0.2, 0.2, 0.005])])))
        T0 = r.x
    if args.opt == 'nm':
        simplex = T0 + np.vstack([np.zeros(3), np.diag([0.05, 0.05, 0.002])])
        r = optimize.minimize(lambda T: -score(T, IA, IB, SA, SB), T0, method='Nelder-Mead',
                              options=dict(xatol=1e-5, fatol=1e-12, initial_simplex=simplex, maxiter=600))
        return r.x, -r.fun
    SA, SB = subsample(SA, args.sub), subsample(SB, args.sub)
    return quad_refine(lambda T: score(T, IA, IB, SA, SB), T0)


def quad_refine(f, T0):
    # iterated 3x3x3 quadratic fits (Newton step on the fitted quadratic), shrinking steps
    G = np.array(np.meshgrid([-1, 0, 1], [-1, 0, 1], [-1, 0, 1], indexing='ij')).reshape(3, -1).T
    T = T0.copy()
    for h in ([0.06, 0.06, 0.002], [0.06, 0.06, 0.002], [0.03, 0.03, 0.001], [0.03, 0.03, 0.001], [0.02, 0.02, 0.0007]):
        h = np.array(h)
        for rep in range(3):
            vals = np.array([f(T + g * h) for g in G])
            u = G.astype(float)
            A = np.column_stack([np.ones(len(u)), u, u[:, 0]**2, u[:, 1]**2, u[:, 2]**2,
                                 u[:, 0] * u[:, 1], u[:, 0] * u[:, 2], u[:, 1] * u[:, 2]])
            c = np.linalg.lstsq(A, vals / vals[13], rcond=None)[0]
            g = c[1:4]
            H = np.array([[2 * c[4], c[7], c[8]], [c[7], 2 * c[5], c[9]], [c[8], c[9], 2 * c[6]]])
            ev = np.linalg.eigvalsh(H)
            if ev.max() < 0:
                step = -np.linalg.solve(H, g)
            else:
                step = np.sign(g) * 1.0
            step = np.clip(step, -1.5, 1.5)
            T = T + step * h
            if np.all(np.abs(step) < 0.3):
                break
    return T, f(T)


# ------- direct long-baseline pairs (--pairs): no chain error, an independent end heading -------
if args.pairs:
    if not args.init:
        sys.exit('--pairs needs --init (a skip-1 run of this script)')
    j = json.load(open(args.init))
    xi = [log2(np.array(j['final'][f'{k}-{k+1}'])) for k in range(N - 1)]
    dts = np.diff(tau)
    dts_ext = np.append(dts, period[-1])
    V = knot_velocities(xi, dts)
    imgs = [render(k, xi, V, dts_ext, not args.noskew) for k in range(N)]
    final = {}
    for a, b in (tuple(int(v) for v in p.split('-')) for p in args.pairs.split(',')):
        if not 0 <= a < b < N:
            sys.exit(f'pair {a}-{b}: scans must satisfy 0 <= A < B < {N}')
        chain = exp2(xi[a])
        for k in range(a + 1, b):
            chain = compose(chain, exp2(xi[k]))
        T, sc = register(imgs[a], imgs[b], chain, coarse=True)
        final[f'{a}-{b}'] = list(map(float, T))
        print(f'pair {a}-{b}: direct x {T[0]:.4f} y {T[1]:.4f} yaw {np.degrees(T[2]):.4f} deg | '
              f'chain x {chain[0]:.4f} y {chain[1]:.4f} yaw {np.degrees(chain[2]):.4f} deg', flush=True)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    json.dump(dict(args=vars(args), final=final), open(args.out, 'w'), indent=1)
    sys.exit(0)

# ---------------- main loop ----------------
skip = args.skip
pairs = [(k, k + skip) for k in range(N - skip)]
dts = np.diff(tau)
dts_ext = np.append(dts, period[-1])
# initial chain: constant velocity guess 2 m forward, refined by coarse search
xi = [np.array([2.0 * d / 0.25, 0.0, 0.0]) for d in dts]
est = {}
history = []
first_coarse = True
if args.init:
    j = json.load(open(args.init))
    xi = [log2(np.array(j['final'][f'{k}-{k+1}'])) for k in range(N - 1)]
    first_coarse = False
for it in range(args.iters):
    V = knot_velocities(xi, dts)
    skew = not args.noskew
    imgs = [render(k, xi, V, dts_ext, skew) for k in range(N)]
    newxi = []
    est = {}
    for (a, b) in pairs:
        if skip == 1:
            T0 = exp2(xi[a])
        else:
            T0 = compose(exp2(xi[a]), exp2(xi[a + 1]))
        T, sc = register(imgs[a], imgs[b], T0, coarse=(it == 0 and first_coarse))
        est[(a, b)] = T
        print(f'it {it} pair {a}-{b}: x {T[0]:.4f} y {T[1]:.4f} yaw {T[2]:.5f} score {sc:.4g}', flush=True)
    if skip == 1:
        xi = [log2(est[(k, k + 1)]) for k in range(N - 1)]
    history.append({f'{a}-{b}': list(map(float, T)) for (a, b), T in est.items()})
    if args.noskew:
        break

# poses at mid-scan reference (GT source_timestamp) from the final trajectory, for skip 1
out = dict(args=vars(args), tau=list(tau), history=history,
           final={f'{a}-{b}': list(map(float, T)) for (a, b), T in est.items()})
if skip == 1:
    V = knot_velocities(xi, dts)
    out['V'] = V.tolist()
os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
json.dump(out, open(args.out, 'w'), indent=1)
