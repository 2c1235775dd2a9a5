"""Ground truth for a scene.

Both references integrate the level-0 texture, reconstructed bilinearly with the
scene's border, over a screen-space pixel filter mapped through M^-1:

- "box": the pixel's unit square, each sample weighted alike (the paper's pixel
  model; for a plain 2^k shrink it is cv2.resize(INTER_AREA)), by S x S
  jittered stratified samples per pixel (render).
- "smooth": a Gaussian exp(-2 r^2) over the disc of radius 1 px (renderers' and
  texture systems' pixel), by deterministic quadrature (render_smooth): the disc
  in polar-like coordinates s = (t cos phi, sin phi) along the pixel's
  principal axes, t in [-1, 1] and phi in [-pi/2, pi/2] by the midpoint rule,
  spaced at most `spacing` level-0 texels apart in the source, so that the
  disc's edge is exact and the only error is the midpoint rule's at the
  texture's kinks (--check-reference measures it).

Samples whose ray misses the plane (behind the horizon) take the texture's mean
under a periodic border and the border value (0) under BORDER_CONSTANT.
"""
import cv2
import numba
import numpy as np

#: Largest distance, in level-0 texels, between the smooth reference's samples.
SPACING = 0.5


def border_index(i, n, border):
    """Indices i of a side of n texels after cv2's border extrapolation
    (cv2.borderInterpolate, vectorised); -1 where BORDER_CONSTANT reads the border value."""
    if border == cv2.BORDER_CONSTANT:
        return np.where((i >= 0) & (i < n), i, -1)
    if border == cv2.BORDER_REPLICATE:
        return np.clip(i, 0, n - 1)
    if border == cv2.BORDER_WRAP:
        return np.mod(i, n)
    if n == 1:
        return np.zeros_like(i)
    # The mirrors: period 2n (REFLECT, edge texels repeated) or 2n - 2 (REFLECT_101).
    period = 2 * n if border == cv2.BORDER_REFLECT else 2 * n - 2
    p = np.mod(i, period)
    return np.where(p < n, p, period - 1 - p if border == cv2.BORDER_REFLECT else period - p)


def bilinear(texture, u, v, border):
    """Bilinear reconstruction at float64 coordinates with pixel centres at
    integers, under any of cv2's border modes (BORDER_CONSTANT with value 0);
    a texture of H x W x C gives C values per point."""
    h, w = texture.shape[:2]
    x0, y0 = np.floor(u), np.floor(v)
    fx, fy = (u - x0).astype(np.float32), (v - y0).astype(np.float32)
    if texture.ndim == 3:
        fx, fy = fx[..., None], fy[..., None]
    x0, y0 = x0.astype(np.int64), y0.astype(np.int64)
    out = np.zeros(u.shape + texture.shape[2:], np.float32)
    for dy, wy in ((0, 1 - fy), (1, fy)):
        yi = border_index(y0 + dy, h, border)
        for dx, wx in ((0, 1 - fx), (1, fx)):
            xi = border_index(x0 + dx, w, border)
            val = texture[np.maximum(yi, 0), np.maximum(xi, 0)]
            inside = (xi >= 0) & (yi >= 0)
            out += wx * wy * np.where(inside[..., None] if texture.ndim == 3 else inside, val, 0)
    return out


def render(scene, kind, S=32, seed=0, spacing=SPACING):
    """The reference image of `scene`: kind is "box" (S x S jittered samples)
    or "smooth" (quadrature, samples at most `spacing` texels apart)."""
    if kind == "smooth":
        return render_smooth(scene, spacing)
    rng = np.random.default_rng(seed)
    w, h = scene.dsize
    to_source = np.linalg.inv(scene.M)
    ys, xs = np.mgrid[0:h, 0:w].astype(np.float64)
    extends = scene.border not in (cv2.BORDER_CONSTANT, cv2.BORDER_TRANSPARENT)
    channels = scene.texture.shape[2:]
    fill = scene.texture.mean(axis=(0, 1)) if extends else np.zeros(channels)
    half = 0.5 if kind == "box" else 1.0
    acc = np.zeros((h, w) + channels, np.float64)
    total = np.zeros((h, w), np.float64)
    for j in range(S):
        for i in range(S):
            # One stratum of the pixel filter's support, jittered per pixel.
            ox = -half + 2 * half * (i + rng.random((h, w))) / S
            oy = -half + 2 * half * (j + rng.random((h, w))) / S
            weight = np.ones((h, w)) if kind == "box" else np.exp(-2 * (ox * ox + oy * oy)) * (ox * ox + oy * oy < 1)
            px, py = xs + ox, ys + oy
            U = to_source[0, 0] * px + to_source[0, 1] * py + to_source[0, 2]
            V = to_source[1, 0] * px + to_source[1, 1] * py + to_source[1, 2]
            W = to_source[2, 0] * px + to_source[2, 1] * py + to_source[2, 2]
            front = W > 0
            Wsafe = np.where(front, W, 1.0)
            value = bilinear(scene.texture, U / Wsafe, V / Wsafe, scene.border)
            per_channel = (...,) + (None,) * len(channels)
            acc += weight[per_channel] * np.where(front[per_channel], value, fill)
            total += weight
    return (acc / total[(...,) + (None,) * len(channels)]).astype(np.float32)


@numba.njit(cache=True, inline="always")
def _bilinear_at(texture, u, v, wrap):
    """The bilinear texture at (u, v), pixel centres at integers."""
    h, w = texture.shape
    x0, y0 = np.floor(u), np.floor(v)
    fx, fy = u - x0, v - y0
    xa, ya = int(x0), int(y0)
    if wrap:
        xa, ya = xa % w, ya % h
        xb, yb = (xa + 1) % w, (ya + 1) % h
    elif xa < 0 or ya < 0 or xa + 1 >= w or ya + 1 >= h:
        t = np.zeros(4)
        for k in range(4):
            xi, yi = xa + (k & 1), ya + (k >> 1)
            if 0 <= xi < w and 0 <= yi < h:
                t[k] = texture[yi, xi]
        return (1 - fy) * ((1 - fx) * t[0] + fx * t[1]) + fy * ((1 - fx) * t[2] + fx * t[3])
    else:
        xb, yb = xa + 1, ya + 1
    return ((1 - fy) * ((1 - fx) * texture[ya, xa] + fx * texture[ya, xb])
            + fy * ((1 - fx) * texture[yb, xa] + fx * texture[yb, xb]))


@numba.njit(cache=True, parallel=True)
def _smooth(texture, to_source, dsize, wrap, fill, spacing, min_points):
    w, h = dsize
    out = np.zeros((h, w), np.float32)
    H = to_source
    for y in numba.prange(h):
        for x in range(w):
            # The Jacobian at the centre: d(u, v)/d(x, y) of the homography.
            c0 = H[2, 0] * x + H[2, 1] * y + H[2, 2]
            u0 = (H[0, 0] * x + H[0, 1] * y + H[0, 2]) / c0
            v0 = (H[1, 0] * x + H[1, 1] * y + H[1, 2]) / c0
            j00, j01 = (H[0, 0] - H[2, 0] * u0) / c0, (H[0, 1] - H[2, 1] * u0) / c0
            j10, j11 = (H[1, 0] - H[2, 0] * v0) / c0, (H[1, 1] - H[2, 1] * v0) / c0
            # Principal axes of J^T J: e1 the screen direction stretched most.
            p, q, r = j00 * j00 + j10 * j10, j00 * j01 + j10 * j11, j01 * j01 + j11 * j11
            mid, dev = 0.5 * (p + r), np.hypot(0.5 * (p - r), q)
            angle = 0.5 * np.arctan2(2 * q, p - r)
            e1x, e1y = np.cos(angle), np.sin(angle)
            e2x, e2y = -e1y, e1x
            # The stretch grows towards the horizon: the grid is sized for the
            # disc's point of smallest depth c (stretch ~ 1 / c^2 at most).
            grow = 1.0
            for sx, sy in ((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)):
                c = c0 + H[2, 0] * sx + H[2, 1] * sy
                if c > 0:
                    grow = max(grow, (c0 / c) ** 2)
            major, minor = np.sqrt(mid + dev) * grow, np.sqrt(max(mid - dev, 0.0)) * grow
            nt = max(min_points, int(np.ceil(2 * major / spacing)))
            nphi = max(min_points, int(np.ceil(np.pi * minor / spacing)))
            acc, total = 0.0, 0.0
            for m in range(nphi):
                phi = -0.5 * np.pi + np.pi * (m + 0.5) / nphi
                cphi, sphi = np.cos(phi), np.sin(phi)
                # Along the chord s = (t cos phi, sin phi), t = -1 + (2n + 1) / nt:
                # homogeneous source coordinates linear in n.
                dt = 2.0 / nt
                px0 = x + sphi * e2x + (-1.0 + 0.5 * dt) * cphi * e1x
                py0 = y + sphi * e2y + (-1.0 + 0.5 * dt) * cphi * e1y
                dpx, dpy = dt * cphi * e1x, dt * cphi * e1y
                A0 = H[0, 0] * px0 + H[0, 1] * py0 + H[0, 2]
                B0 = H[1, 0] * px0 + H[1, 1] * py0 + H[1, 2]
                C0 = H[2, 0] * px0 + H[2, 1] * py0 + H[2, 2]
                dA, dB, dC = H[0, 0] * dpx + H[0, 1] * dpy, H[1, 0] * dpx + H[1, 1] * dpy, H[2, 0] * dpx + H[2, 1] * dpy
                rowWeight = np.exp(-2 * sphi * sphi) * cphi * cphi
                for n in range(nt):
                    t = -1.0 + (n + 0.5) * dt
                    weight = rowWeight * np.exp(-2 * t * t * cphi * cphi)
                    cw = C0 + n * dC
                    if cw > 0:
                        value = _bilinear_at(texture, (A0 + n * dA) / cw, (B0 + n * dB) / cw, wrap)
                    else:
                        value = fill
                    acc += weight * value
                    total += weight
            out[y, x] = acc / total
    return out


def render_smooth(scene, spacing=SPACING, min_points=16):
    """The smooth reference by quadrature, samples at most `spacing` level-0
    texels apart and at least min_points along each axis of the disc."""
    wrap = scene.border == cv2.BORDER_WRAP
    fill = float(scene.texture.mean()) if wrap else 0.0
    return _smooth(scene.texture.astype(np.float64), np.linalg.inv(scene.M), scene.dsize, wrap, fill,
                   float(spacing), int(min_points))
