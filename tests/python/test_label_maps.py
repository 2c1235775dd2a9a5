"""Label maps (instance masks, segmentation classes) warp as cv2 warps them:
int8 and int32 with INTER_NEAREST, to the bit; int64 as int32, as cv2 reads it,
but never with a label changed (cv2 4 wraps values beyond int32 around); with
the other flags, which filter, refused as cv2 refuses them."""

import cv2
import numpy as np
import pytest

import mipwarp
from helpers import scaling

H = np.array([[0.61, 0.08, 3.3], [-0.05, 0.57, 2.1], [0.0004, 0.0007, 1.0]])  # source to destination
A = H[:2]


def labels(dtype, shape=(80, 96)):
    """Distinct labels over the dtype's range: 7680 instances, the int32 ones beyond 65,535."""
    count = shape[0] * shape[1]
    span = {np.int8: (-128, 127), np.int32: (70_000, 2_000_000_000), np.int64: (-2**31, 2**31 - 1)}[dtype]
    values = np.linspace(span[0], span[1], count).round()
    return np.random.default_rng(3).permutation(values).astype(dtype).reshape(shape)


@pytest.mark.parametrize("dtype", [np.int8, np.int32])
@pytest.mark.parametrize("channels", [1, 3])
def test_nearest_is_cv2s_to_the_bit(dtype, channels):
    src = labels(dtype)
    if channels > 1:
        src = np.dstack([src, np.roll(src, 1), np.roll(src, 2)])
    for flags in (cv2.INTER_NEAREST, cv2.INTER_NEAREST | cv2.WARP_INVERSE_MAP):
        for mode in (cv2.BORDER_CONSTANT, cv2.BORDER_REFLECT_101):
            ours = mipwarp.warpPerspective(src, H, (64, 48), flags=flags, borderMode=mode, borderValue=-5)
            theirs = cv2.warpPerspective(src, H, (64, 48), flags=flags, borderMode=mode, borderValue=-5)
            assert ours.dtype == theirs.dtype == dtype
            np.testing.assert_array_equal(ours, theirs)
            np.testing.assert_array_equal(mipwarp.warpAffine(src, A, (64, 48), flags=flags, borderMode=mode),
                                          cv2.warpAffine(src, A, (64, 48), flags=flags, borderMode=mode))
    xy = np.dstack(np.meshgrid(np.arange(64, dtype=np.float32) * 1.3 + 0.4, np.arange(48, dtype=np.float32) * 1.6))
    np.testing.assert_array_equal(mipwarp.remap(src, xy, None, cv2.INTER_NEAREST),
                                  cv2.remap(src, xy, None, cv2.INTER_NEAREST))


def test_no_label_is_lost_or_made():
    """More than 65,535 int32 instances: every output label is one of the source's, and an identity keeps all."""
    src = labels(np.int32)
    out = mipwarp.warpPerspective(src, scaling(0.5), (48, 40), flags=cv2.INTER_NEAREST)
    assert set(np.unique(out)) <= set(np.unique(src))
    np.testing.assert_array_equal(mipwarp.warpPerspective(src, np.eye(3), (96, 80), flags=cv2.INTER_NEAREST), src)


def test_int64_is_read_as_int32_as_cv2_reads_it():
    src = labels(np.int64)  # every value fits int32, its ends included
    ours = mipwarp.warpPerspective(src, H, (64, 48), flags=cv2.INTER_NEAREST)
    theirs = cv2.warpPerspective(src, H, (64, 48), flags=cv2.INTER_NEAREST)
    assert ours.dtype == theirs.dtype == np.int32
    np.testing.assert_array_equal(ours, theirs)


@pytest.mark.parametrize("value", [2**31, -2**31 - 1, 2**40 + 5])
def test_int64_beyond_int32_is_refused_not_wrapped(value):
    src = labels(np.int64)
    src[7, 9] = value
    with pytest.raises(ValueError, match=f"src of dtype int64 is warped as int32.*outside int32's range: .*{value}"):
        mipwarp.warpPerspective(src, H, (64, 48), flags=cv2.INTER_NEAREST)


@pytest.mark.parametrize("dtype", [np.int8, np.int32, np.int64])
@pytest.mark.parametrize("flags", [cv2.INTER_LINEAR, cv2.INTER_CUBIC, cv2.INTER_AREA, cv2.INTER_LANCZOS4])
def test_filtering_a_label_map_is_refused_as_cv2_refuses_it(dtype, flags):
    src = labels(np.int32 if dtype == np.int64 else dtype).astype(dtype)
    with pytest.raises(cv2.error):
        cv2.warpPerspective(src, H, (64, 48), flags=flags)
    name = np.dtype(dtype).name
    with pytest.raises(TypeError, match=f"src of dtype {name} warps only with INTER_NEAREST, as in cv2"):
        mipwarp.warpPerspective(src, H, (64, 48), flags=flags)
    with pytest.raises(TypeError, match=f"src of dtype {name} warps only with INTER_NEAREST"):
        mipwarp.remap(src, np.zeros((4, 4, 2), np.float32), None, flags)
    with pytest.raises(TypeError, match=f"Mipmap: src must be a numpy array of dtype .* got an array of dtype {name}"):
        mipwarp.Mipmap(src)
