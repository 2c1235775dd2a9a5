"""What a Mipmap owns: level 0 is a copy of a writable source (writing into the
source afterwards changes no warp of the pyramid) and the source itself when it
is read-only; levels from fromLevels alike. And no Mipmap outlives the
interpreter: nanobind reports none leaked at exit."""

import subprocess
import sys

import numpy as np
import pytest

import mipwarp
from helpers import random_image, scaling

H = scaling(0.3)


def test_writing_into_the_source_afterwards_changes_nothing():
    img = random_image((60, 80, 3), np.uint8)
    original = img.copy()
    pyramid = mipwarp.Mipmap(img)
    img[:] = 255 - img  # what the issue saw: a new level 0 with the old upper levels
    np.testing.assert_array_equal(pyramid.level(0), original)
    assert not np.shares_memory(pyramid.level(0), img)
    np.testing.assert_array_equal(mipwarp.warpPerspective(pyramid, H, (24, 18)),
                                  mipwarp.warpPerspective(original, H, (24, 18)))
    for flags in (mipwarp.INTER_NEAREST, mipwarp.INTER_CUBIC | mipwarp.WARP_INVERSE_MAP):  # level 0 itself
        np.testing.assert_array_equal(mipwarp.warpPerspective(pyramid, H, (24, 18), flags=flags),
                                      mipwarp.warpPerspective(original, H, (24, 18), flags=flags))


def test_a_read_only_source_is_shared():
    img = random_image((60, 80), np.float32)
    img.setflags(write=False)
    pyramid = mipwarp.Mipmap(img)
    assert np.shares_memory(pyramid.level(0), img)
    assert not pyramid.level(0).flags.writeable


def test_levels_are_copied_unless_read_only():
    img = random_image((6, 8), np.uint16)
    levels = [img, random_image((3, 4), np.uint16, 1), random_image((2, 2), np.uint16, 2),
              random_image((1, 1), np.uint16, 3)]
    levels[2].setflags(write=False)
    pyramid = mipwarp.Mipmap.fromLevels(levels)
    before = [pyramid.level(i).copy() for i in range(4)]
    for level in levels[:2] + levels[3:]:
        level[:] = 7
    for i in range(4):
        np.testing.assert_array_equal(pyramid.level(i), before[i])
    assert [np.shares_memory(pyramid.level(i), levels[i]) for i in range(4)] == [False, False, True, False]


@pytest.mark.parametrize("made", [
    "mipwarp.Mipmap.fromLevels([np.zeros((2, 2), np.uint8), np.zeros((1, 1), np.uint8)])",
    # levels of one Mipmap made into another: the one that leaked
    "[mipwarp.Mipmap.fromLevels([p.level(i) for i in range(p.levels)]) for p in [mipwarp.Mipmap(np.ones((5, 3)))]]",
    "[mipwarp.Mipmap(p.level(0)) for p in [mipwarp.Mipmap(np.ones((5, 3)))]]",
    "mipwarp.Mipmap(np.zeros((8, 8, 3), np.float32))",
    "mipwarp.Mipmap(np.zeros((8, 8), np.uint8)).level(0)",
    "mipwarp.warpPerspective(mipwarp.Mipmap(np.zeros((8, 8), np.uint8)), np.eye(3), (4, 4))",
])
def test_no_instance_leaks_at_exit(made):
    """A Mipmap held at module level until the interpreter exits (the issue: 8 runs of 8 printed a leak)."""
    script = f"import numpy as np, mipwarp\nkept = {made}\n"
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert "leaked" not in run.stderr, run.stderr
