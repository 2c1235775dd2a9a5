"""Helpers shared by the Python tests: seeded random images of every dtype
and the matrices of common warps."""

import numpy as np

DTYPES = [np.uint8, np.uint16, np.float32, np.float64]


def random_image(shape, dtype, seed=0):
    """A seeded noise image of `shape`, spanning the dtype's range (floats in [0, 1])."""
    values = np.random.default_rng(seed).random(shape)
    if np.issubdtype(dtype, np.integer):
        return (values * np.iinfo(dtype).max).round().astype(dtype)
    return values.astype(dtype)


def translation(dx, dy):
    return np.array([[1.0, 0.0, dx], [0.0, 1.0, dy], [0.0, 0.0, 1.0]])


def scaling(s, dx=0.0, dy=0.0):
    return np.array([[s, 0.0, dx], [0.0, s, dy], [0.0, 0.0, 1.0]])
