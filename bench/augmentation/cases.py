"""The augmentation set: what a training pipeline's geometric transforms ask
of a warp (issue 30). 256 x 256 RGB uint8 photos, warped to 256 x 256 by
similarities at 0.5-0.99, shears, and perspectives with 5-15 % corner
jitter, each under every border mode a pipeline uses. Everything is
generated from fixed seeds (nothing is downloaded).
"""
import os
import sys
from dataclasses import dataclass

import cv2
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "quality"))
import scenes  # noqa: E402

SIZE = 256

BORDERS = {"constant": cv2.BORDER_CONSTANT, "replicate": cv2.BORDER_REPLICATE, "reflect": cv2.BORDER_REFLECT,
           "reflect101": cv2.BORDER_REFLECT_101, "wrap": cv2.BORDER_WRAP}


@dataclass
class Case:
    name: str            # the warp, e.g. "rotate0.7"
    border_name: str     # a key of BORDERS
    texture: np.ndarray  # SIZE x SIZE x 3 uint8
    M: np.ndarray        # 2x3 (warpAffine) or 3x3 (warpPerspective), source -> destination
    dsize: tuple         # (width, height)

    @property
    def border(self):
        return BORDERS[self.border_name]

    @property
    def affine(self):
        return self.M.shape[0] == 2

    @property
    def M3(self):
        """M as 3x3, as bench/quality/reference.py takes it."""
        return self.M if not self.affine else np.vstack([self.M, [0, 0, 1]])

    @property
    def key(self):
        return f"{self.name}/{self.border_name}"


def photo(size=SIZE, seed=7):
    """An RGB 'photo': 1/f-noise colour fields (foliage, stone), a few hard
    anti-aliased shapes and a line of text, the fine detail that aliases when
    shrunk. uint8, rendered at 4x and reduced by area so it is not aliased itself."""
    big = size * 4
    rng = np.random.default_rng(seed)
    fields = [scenes.natural(big, seed=seed + k) for k in range(3)]
    mix = np.array([[0.7, 0.2, 0.1], [0.2, 0.6, 0.2], [0.1, 0.3, 0.6]])
    img = np.stack([sum(mix[c, k] * fields[k] for k in range(3)) for c in range(3)], -1)
    img = np.clip(np.round(img * 255), 0, 255).astype(np.uint8)
    for _ in range(6):
        colour = tuple(float(x) for x in rng.uniform(0, 255, 3))
        centre = tuple(int(x) for x in rng.uniform(0, big, 2))
        if rng.random() < 0.5:
            cv2.circle(img, centre, int(rng.uniform(big / 20, big / 6)), colour, -1, cv2.LINE_AA)
        else:
            cv2.rectangle(img, centre, tuple(c + int(rng.uniform(big / 12, big / 4)) for c in centre), colour,
                          int(rng.uniform(4, 16)), cv2.LINE_AA)
    for k in range(3):
        cv2.putText(img, "mipwarp 2026 augment", (16, big // 4 + k * big // 3), cv2.FONT_HERSHEY_SIMPLEX,
                    big / 400, (250, 250, 240), 3, cv2.LINE_AA)
    return cv2.resize(img, (size, size), interpolation=cv2.INTER_AREA)


def similarity(angle_deg, scale, size=SIZE):
    """Turn by angle and scale about the centre: what Affine/SafeRotate/ShiftScaleRotate draw."""
    c = (size - 1) / 2
    return cv2.getRotationMatrix2D((c, c), angle_deg, scale)


def shear(angle_deg, scale, size=SIZE):
    """A horizontal shear by angle, then a uniform scale, about the centre."""
    c = (size - 1) / 2
    A = scale * np.array([[1, np.tan(np.deg2rad(angle_deg))], [0, 1]])
    return np.hstack([A, (np.array([c, c]) - A @ [c, c])[:, None]])


def perspective(jitter, scale, seed, size=SIZE):
    """albumentations' Perspective: each corner moved by up to `jitter` of the
    side, the whole shrunk by `scale` about the centre."""
    rng = np.random.default_rng(seed)
    corners = np.float32([[0, 0], [size - 1, 0], [size - 1, size - 1], [0, size - 1]])
    c = (size - 1) / 2
    moved = c + scale * (corners - c + rng.uniform(-jitter, jitter, (4, 2)).astype(np.float32) * size)
    return cv2.getPerspectiveTransform(corners, moved.astype(np.float32)).astype(np.float64)


def warps():
    """name -> M of the set's warps."""
    out = {f"rotate{s}": similarity(13 + 29 * k, s) for k, s in enumerate([0.5, 0.6, 0.7, 0.8, 0.9, 0.98])}
    out["safe_rotate0.76"] = similarity(37, 0.76)
    out["shear10_0.55"] = shear(10, 0.55)
    out["shear10_0.6"] = shear(10, 0.6)
    out["shear10_0.9"] = shear(10, 0.9)
    for k, (jitter, scale) in enumerate([(0.05, 0.9), (0.10, 0.7), (0.15, 0.8)]):
        out[f"perspective{int(jitter * 100)}_{scale}"] = perspective(jitter, scale, seed=11 + k)
    return out


def make_cases(borders=tuple(BORDERS), names=None):
    texture = photo()
    return [Case(name, b, texture, M, (SIZE, SIZE)) for name, M in warps().items()
            if names is None or name in names for b in borders]
