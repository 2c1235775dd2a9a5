"""Helpers shared by the Python tests: seeded random images of every dtype,
the matrices of common warps, and the C++ twin of the rectify tool."""

import os
import subprocess

import numpy as np

#: The C++ twin, where the build tree of tests/run_all.sh holds it.
CPP_RECTIFY = os.path.join(os.path.dirname(__file__), "..", "..", "build", "samples", "mipwarp_rectify")


def cpp_twin_runs():
    """Whether the C++ twin is built and starts here: .ci/wheel-test.sh runs
    this suite where Debian's OpenCV, which the build links, is hidden."""
    if not os.access(CPP_RECTIFY, os.X_OK):
        return False
    try:
        return subprocess.run([CPP_RECTIFY, "--help"], capture_output=True, timeout=120).returncode == 0
    except (OSError, subprocess.TimeoutExpired):
        return False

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
