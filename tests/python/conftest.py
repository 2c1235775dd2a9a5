"""Shared helpers of the Python tests: seeded random images of every dtype."""

import numpy as np
import pytest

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


@pytest.fixture
def image():
    return random_image((48, 64, 3), np.uint8)
