#!/usr/bin/env python3
"""The VSAM perception-to-action loop in Python with NumPy and MiniSom 2.3.6: the anchor of
`compare_somrl vsam-loop` (benches/compare/vsam_loop.rs), the same loop step for step.

One step: the next action of the same 64-bit LCG; the VSAM robot's move (the exact arc of a
differential drive, a move into the wall cut at the contact: robot-model's Body::move_by, in
scalar Python); the 160 x 120 camera image rendered with NumPy (one ray per column cast against
the arena's walls at once, every pixel classified floor / black band / wall / above the wall by
the height at which its ray meets the wall); the VSAM preprocessing (black pixels counted per
cell, the 20% threshold, the blur C(d) = 1, 0.66, 0.33 over Chebyshev rings, by small matrix
products); MiniSom's winner() on the 10 x 10 map with the weights that
`compare_somrl vsam-write` wrote; the transition counted in a NumPy array n(s, a, s').

    python anchors_vsam.py loop DIR STEPS REPS    per-step time, JSON {"median_s": .., "runs": [..]}
    python anchors_vsam.py check DIR STEPS        compares with `compare_somrl vsam-check DIR STEPS`
"""
import json
import math
import statistics
import sys
import time

import numpy as np

# robot-model's VsamConfig::paper: a 90 x 180 cm arena, a 10 cm body, wheels 20 cm apart at
# 10 cm/s, 1 s an action; Camera::vsam; Scene::vsam; Preprocessor::vsam; ActionSet::six.
ARENA_W, ARENA_H = 90.0, 180.0
RADIUS, WHEEL_BASE, MAX_SPEED, DT = 10.0, 20.0, 10.0, 1.0
ACTIONS = [(1.0, 1.0), (1.0, 0.0), (-1.0, 0.0), (-1.0, -1.0), (0.0, -1.0), (0.0, 1.0)]
WIDTH, HEIGHT, HFOV, CAM_H, FORWARD, TILT = 160, 120, math.radians(60.0), 20.0, 5.0, math.radians(20.0)
BAND_H, WALL_H = 5.0, 40.0
# Gray levels indexed by the number of true tests "ray above the wall", "above the band",
# "not on the floor" (each implies the next): floor, band, wall, above.
LEVELS = np.array([230, 0, 180, 120], np.uint8)
COLS, ROWS, THRESHOLD, BLACK = 12, 9, 0.2, 64
# Blur levels indexed by how many of "cell set", "a set cell within 1", "within 2" hold.
BLUR = np.array([0.0, 0.33, 0.66, 1.0], np.float32)
SIDE, DIM = 10, COLS * ROWS
START = (45.0, 90.0, 0.0)
TAU = 2.0 * math.pi


class Lcg:
    """Knuth's MMIX LCG from state 1; action = (state >> 33) mod 6 (as vsam_loop.rs)."""

    def __init__(self):
        self.s = 1

    def action(self):
        self.s = (self.s * 6364136223846793005 + 1442695040888963407) & 0xFFFFFFFFFFFFFFFF
        return (self.s >> 33) % 6


def wrap(a):
    """Rust's wrap_angle: a.rem_euclid(TAU) into (-pi, pi]."""
    r = math.fmod(a, TAU)
    if r < 0.0:
        r += TAU
    return r - TAU if r > math.pi else r


def advance(pose, left, right, dt):
    """DiffDrive::advance: the exact arc."""
    x, y, th = pose
    v, w = 0.5 * (left + right), (right - left) / WHEEL_BASE
    dth = w * dt
    if abs(dth) < 1e-12:
        x, y = x + v * dt * math.cos(th), y + v * dt * math.sin(th)
    else:
        r = v / w
        s0, c0, s1, c1 = math.sin(th), math.cos(th), math.sin(th + dth), math.cos(th + dth)
        x, y = x + r * (s1 - s0), y - r * (c1 - c0)
    return (x, y, wrap(th + dth))


def fits(x, y):
    """Arena::circle_fits for the empty arena: inside, and RADIUS from each of the four walls
    (Segment::distance_to, clamped projection)."""
    if not (x > 0.0 and y > 0.0 and x < ARENA_W and y < ARENA_H):
        return False
    best = math.inf
    for ax, ay, ex, ey in SEGMENTS:
        t = min(max(((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey), 0.0), 1.0)
        dx, dy = x - (ax + ex * t), y - (ay + ey * t)
        best = min(best, math.sqrt(dx * dx + dy * dy))
    return best >= RADIUS


def move(pose, left, right, dt):
    """Body::move_by: the arc in pieces of half the radius, the contact found by bisection.
    Returns (pose, stalled)."""
    v, w = 0.5 * (left + right), (right - left) / WHEEL_BASE
    ok = lambda f: fits(*advance(pose, left, right, dt * f)[:2])
    length = abs(v) * dt
    turn = math.inf if w == 0.0 else TAU * abs(v / w)
    reach = math.pi * math.hypot(ARENA_W, ARENA_H) + RADIUS
    swept = min(length, turn, reach)
    end = swept / abs(v) / dt if swept < length else 1.0
    pieces = max(math.ceil(swept / (0.5 * RADIUS)), 1)
    frac = (lambda k: k / pieces) if end == 1.0 else (lambda k: end * k / pieces)
    k = next((k for k in range(1, pieces + 1) if not ok(frac(k))), None)
    if k is None:
        p = advance(pose, left, right, dt)
        if fits(p[0], p[1]):
            return p, False
        return advance(pose, left, right, dt * end), True
    lo, hi = frac(k - 1), frac(k)
    for _ in range(10):
        mid = 0.5 * (lo + hi)
        if ok(mid):
            lo = mid
        else:
            hi = mid
    return (advance(pose, left, right, dt * lo) if lo > 0.0 else pose), True


# The walls: (a.x, a.y, e.x, e.y) with e = b - a, counter-clockwise from the origin.
CORNERS = [(0.0, 0.0), (ARENA_W, 0.0), (ARENA_W, ARENA_H), (0.0, ARENA_H)]
SEGMENTS = [(a[0], a[1], b[0] - a[0], b[1] - a[1]) for a, b in zip(CORNERS, CORNERS[1:] + CORNERS[:1])]
SEG = np.array(SEGMENTS)  # (4, 4)


class Camera:
    """Camera::vsam's tables: each column's azimuth, each pixel's slope (rise per cm)."""

    def __init__(self):
        f = (WIDTH / 2.0) / math.tan(HFOV / 2.0)
        st, ct = math.sin(TILT), math.cos(TILT)
        xc = (np.arange(WIDTH) + 0.5 - WIDTH / 2.0) / f
        yc = (np.arange(HEIGHT) + 0.5 - HEIGHT / 2.0) / f
        self.azimuth = np.arctan2(-xc, ct)
        fwd = ct - yc[:, None] * st
        up = -st - yc[:, None] * ct
        self.slope = up / np.sqrt(fwd * fwd + xc[None, :] * xc[None, :])  # (rows, cols)
        self.range = 2.0 * (ARENA_W + ARENA_H)
        self.img = np.empty((HEIGHT, WIDTH), np.uint8)

    def render(self, pose):
        x, y, th = pose
        ox, oy = x + math.cos(th) * FORWARD, y + math.sin(th) * FORWARD
        ang = th + self.azimuth
        dx, dy = np.cos(ang)[:, None], np.sin(ang)[:, None]  # (cols, 1)
        ax, ay, ex, ey = SEG.T
        wx, wy = ax - ox, ay - oy
        denom = dx * ey - dy * ex  # (cols, 4)
        t = (wx * ey - wy * ex) / denom
        u = (wx * dy - wy * dx) / denom
        hit = (denom != 0.0) & (t >= 0.0) & (u >= 0.0) & (u <= 1.0) & (t <= self.range)
        wall = np.where(hit, t, self.range).min(axis=1)  # (cols,)
        # The height at which each pixel's ray meets the wall. camera.rs tests the floor as
        # "slope < 0 and H <= -slope x wall": with H > 0 that is exactly z <= 0 in floating
        # point (H + p rounds to <= 0 exactly when H <= -p), so one array serves the three tests.
        z = CAM_H + wall * self.slope
        level = (z >= WALL_H).view(np.uint8) + (z >= BAND_H).view(np.uint8)
        level += (z > 0.0).view(np.uint8)
        np.take(LEVELS, level, out=self.img)
        return self.img


class Preprocessor:
    """Preprocessor::vsam: a pixel is black at gray level <= 64; row y falls in cell row
    y * 9 // 120 and column x in cell column i where i * 160 // 12 <= x < (i + 1) * 160 // 12; a
    cell is 1 when its black count is >= 0.2 x (its column span x its row span), the row span
    taken from the bounds i * 120 // 9 (as preprocess.rs counts and divides); then the blur.

    The counts are two products with 0/1 membership matrices (exact in f32: at most 196 per
    cell), and "a set cell within Chebyshev distance k" two products with band matrices
    (|i - j| <= k): on arrays this small the fastest NumPy idioms (np.add.reduceat and
    sliding-window maxima took 4x and 20x longer here)."""

    def __init__(self):
        ys = np.arange(HEIGHT) * ROWS // HEIGHT
        xs = np.searchsorted(np.arange(COLS) * WIDTH // COLS, np.arange(WIDTH), side="right") - 1
        self.rows = (ys[None, :] == np.arange(ROWS)[:, None]).astype(np.float32)  # (9, 120)
        self.cols = (xs[:, None] == np.arange(COLS)[None, :]).astype(np.float32)  # (160, 12)
        span = lambda n, cells: np.diff(np.arange(cells + 1) * n // cells)
        self.threshold = THRESHOLD * (span(HEIGHT, ROWS)[:, None] * span(WIDTH, COLS)[None, :]).astype(np.float64)
        band = lambda n, k: (np.abs(np.arange(n)[:, None] - np.arange(n)[None, :]) <= k).astype(np.float32)
        self.near = [(band(ROWS, k), band(COLS, k)) for k in (1, 2)]

    def features(self, img):
        counts = self.rows @ (img <= BLACK).astype(np.float32) @ self.cols
        cells = counts >= self.threshold
        c = cells.astype(np.float32)
        level = cells.view(np.uint8) + sum(((r @ c @ k) > 0.0).view(np.uint8) for r, k in self.near)
        return BLUR[level].ravel()


def minisom_map(d):
    import minisom
    w = np.fromfile(f"{d}/vsam_weights.f32", dtype="<f4").reshape(SIDE, SIDE, DIM)
    som = minisom.MiniSom(SIDE, SIDE, DIM, sigma=3.0, learning_rate=0.9, random_seed=1)
    som._weights = w.astype(np.float64)
    return som


class Loop:
    def __init__(self, som):
        self.som, self.cam, self.pre, self.lcg = som, Camera(), Preprocessor(), Lcg()
        self.pose = START
        self.counts = np.zeros((SIDE * SIDE, 6, SIDE * SIDE), np.int64)
        self.reward_sums = np.zeros((SIDE * SIDE, 6, SIDE * SIDE))
        self.state = self.winner(self.pre.features(self.cam.render(self.pose)))

    def winner(self, x):
        i, j = self.som.winner(x)
        return int(i) * SIDE + int(j)

    def step(self):
        a = self.lcg.action()
        left, right = ACTIONS[a]
        self.pose, stalled = move(self.pose, left * MAX_SPEED, right * MAX_SPEED, DT)
        x = self.pre.features(self.cam.render(self.pose))
        s = self.winner(x)
        self.counts[self.state, a, s] += 1
        self.reward_sums[self.state, a, s] += -1.0 if stalled else 0.0
        self.state = s
        return a, x, s


def loop(d, steps, reps):
    som = minisom_map(d)
    runs = []
    with np.errstate(divide="ignore", invalid="ignore"):
        for _ in range(reps):
            lp = Loop(som)
            t = time.perf_counter()
            for _ in range(steps):
                lp.step()
            runs.append((time.perf_counter() - t) / steps)
            assert lp.counts.sum() == steps
    print(json.dumps({"median_s": statistics.median(runs), "runs": runs}))


def check(d, steps):
    """Runs the loop for `steps` steps and compares each step with what vsam-check wrote."""
    som = minisom_map(d)
    with np.errstate(divide="ignore", invalid="ignore"):
        lp = Loop(som)
        poses, actions, frames, feats, winners = [], [], [], [], [lp.state]
        for _ in range(steps):
            a, x, s = lp.step()
            poses.append(lp.pose)
            actions.append(a)
            frames.append(lp.cam.img.copy())
            feats.append(x)
            winners.append(s)
    r_poses = np.fromfile(f"{d}/check_poses.f64", "<f8").reshape(steps, 3)
    r_actions = np.fromfile(f"{d}/check_actions.u8", np.uint8)
    r_frames = np.fromfile(f"{d}/check_frames.u8", np.uint8).reshape(steps, HEIGHT, WIDTH)
    r_feats = np.fromfile(f"{d}/check_features.f32", "<f4").reshape(steps, DIM)
    r_winners = np.fromfile(f"{d}/check_winners.u32", "<u4")
    r_counts = np.fromfile(f"{d}/check_counts.u32", "<u4").reshape(lp.counts.shape)
    poses, frames, feats, winners = np.array(poses), np.array(frames), np.array(feats), np.array(winners)
    pose_diff = np.abs(poses - r_poses).max(axis=1)
    diverged = np.flatnonzero(pose_diff > 1e-9)
    w64 = som._weights.reshape(SIDE * SIDE, DIM)
    # Each winner judged on the features it was computed from: a mismatch is a near-tie when
    # the two units' f64 distances to the features differ by under 1e-5 relative.
    mismatched, near_ties = 0, 0
    for k in np.flatnonzero(winners != r_winners):
        x = feats[k - 1] if k > 0 else None
        if x is None:
            mismatched += 1
            continue
        dist = np.linalg.norm(w64 - x.astype(np.float64), axis=1)
        mismatched += 1
        near_ties += abs(dist[winners[k]] - dist[r_winners[k]]) <= 1e-5 * dist[winners[k]]
    # The winner step alone: MiniSom's winners of somrl's features against somrl's winners.
    on_rust = np.array([int(np.ravel_multi_index(som.winner(x), (SIDE, SIDE))) for x in r_feats])
    out = {
        "steps": steps,
        "actions_equal": int((np.array(actions) == r_actions).sum()),
        "poses_max_abs_diff": float(pose_diff.max()),
        "first_pose_divergence": int(diverged[0]) if diverged.size else None,
        "pixels_equal_fraction": float((frames == r_frames).mean()),
        "frames_identical": int((frames == r_frames).all(axis=(1, 2)).sum()),
        "features_max_abs_diff": float(np.abs(feats - r_feats).max()),
        "features_identical": int((feats == r_feats).all(axis=1).sum()),
        "winners_equal": int((winners == r_winners).sum()),
        "winners_compared": int(winners.size),
        "winner_mismatches_near_ties": int(near_ties),
        "winner_mismatches_other": int(mismatched - near_ties),
        "minisom_winners_of_somrl_features_equal": int((on_rust == r_winners[1:]).sum()),
        "transition_counts_equal": bool((lp.counts == r_counts).all()),
        "distinct_winners": int(np.unique(winners).size),
        "stalled_steps": int(-lp.reward_sums.sum()),
    }
    print(json.dumps(out))


if __name__ == "__main__":
    name, d = sys.argv[1], sys.argv[2]
    args = [int(a) for a in sys.argv[3:]]
    {"loop": loop, "check": check}[name](d, *args)
