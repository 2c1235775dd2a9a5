"""Supersampled ground truth for a scene.

Both references integrate the level-0 texture, reconstructed bilinearly with the
scene's border, over a screen-space pixel filter mapped through M^-1, by S x S
jittered stratified samples per pixel:

- "box": the pixel's unit square, each sample weighted alike (the paper's pixel
  model; for a plain 2^k shrink it is cv2.resize(INTER_AREA)).
- "smooth": a Gaussian exp(-2 r^2) over the disc of radius 1 px (the square
  [-1, 1]^2 is sampled and the weight is 0 outside the disc), so that no method
  wins by matching one reference's shape.

Samples whose ray misses the plane (behind the horizon) take the texture's mean
under a periodic border and the border value (0) under BORDER_CONSTANT.
"""
import cv2
import numpy as np


def bilinear(texture, u, v, border):
    """Bilinear reconstruction at float64 coordinates with pixel centres at integers."""
    h, w = texture.shape
    x0, y0 = np.floor(u), np.floor(v)
    fx, fy = (u - x0).astype(np.float32), (v - y0).astype(np.float32)
    x0, y0 = x0.astype(np.int64), y0.astype(np.int64)
    out = np.zeros(u.shape, np.float32)
    for dy, wy in ((0, 1 - fy), (1, fy)):
        for dx, wx in ((0, 1 - fx), (1, fx)):
            xi, yi = x0 + dx, y0 + dy
            if border == cv2.BORDER_WRAP:
                val = texture[yi % h, xi % w]
            else:  # BORDER_CONSTANT with value 0
                inside = (xi >= 0) & (xi < w) & (yi >= 0) & (yi < h)
                val = np.where(inside, texture[np.clip(yi, 0, h - 1), np.clip(xi, 0, w - 1)], 0)
            out += wx * wy * val
    return out


def render(scene, kind, S=32, seed=0):
    """The reference image of `scene`: kind is "box" or "smooth"."""
    rng = np.random.default_rng(seed)
    w, h = scene.dsize
    to_source = np.linalg.inv(scene.M)
    ys, xs = np.mgrid[0:h, 0:w].astype(np.float64)
    fill = float(scene.texture.mean()) if scene.border == cv2.BORDER_WRAP else 0.0
    half = 0.5 if kind == "box" else 1.0
    acc = np.zeros((h, w), np.float64)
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
            acc += weight * np.where(front, value, fill)
            total += weight
    return (acc / total).astype(np.float32)
