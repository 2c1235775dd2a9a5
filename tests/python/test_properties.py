"""Property tests (hypothesis): for random images, homographies, sizes,
dtypes, filters, border modes and options, the invariants every warp keeps.

- the output has the requested shape and the source's dtype;
- a float output is finite, and with a convex reconstruction (INTER_NEAREST,
  INTER_LINEAR) it lies between the smallest and largest of the source, the
  border value and what BORDER_TRANSPARENT leaves;
- a constant image stays constant (with the border value and the untouched
  pixels set to the same constant);
- the identity reproduces the source exactly;
- a pyramid built once gives the bits of a warp from the array, every time.

The examples come from the profiles in conftest.py (derandomized by default).
Every case hypothesis has found is pinned below with @example, so it runs in
every profile, whatever is drawn.
"""

import cv2
import numpy as np
from hypothesis import example, given
from hypothesis import strategies as st

import mipwarp
from helpers import DTYPES, random_image

FILTERS = [mipwarp.FILTER_GAUSSIAN, mipwarp.FILTER_TRILINEAR, mipwarp.FILTER_EWA]
BORDERS = [cv2.BORDER_CONSTANT, cv2.BORDER_REPLICATE, cv2.BORDER_REFLECT, cv2.BORDER_REFLECT_101,
           cv2.BORDER_WRAP, cv2.BORDER_TRANSPARENT]
INTERPOLATIONS = [cv2.INTER_NEAREST, cv2.INTER_LINEAR, cv2.INTER_CUBIC, cv2.INTER_LANCZOS4, cv2.INTER_AREA]
CONVEX = {cv2.INTER_NEAREST, cv2.INTER_LINEAR, cv2.INTER_AREA}



@st.composite
def homographies(draw):
    """A well-conditioned homography: per-axis scales exp(+-4), rotation, shear,
    translation and a perspective row that may put the horizon in the image."""
    sx, sy = np.exp(draw(st.floats(-4, 4))), np.exp(draw(st.floats(-4, 4)))
    a, k = draw(st.floats(-np.pi, np.pi)), draw(st.floats(-1, 1))
    tx, ty = draw(st.floats(-100, 100)), draw(st.floats(-100, 100))
    px, py = draw(st.floats(-0.05, 0.05)), draw(st.floats(-0.05, 0.05))
    R = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    H = np.array([[sx, k * sx, tx], [0, sy, ty], [px, py, 1]]) @ R
    singular = np.linalg.svd(H, compute_uv=False)
    if singular[-1] < 1e-9 * singular[0]:
        H = np.eye(3)  # too close to singular: degenerate footprints, tested in test_cv2_parity.py
    return H


@st.composite
def warps(draw):
    dtype = draw(st.sampled_from(DTYPES))
    h, w = draw(st.integers(1, 24)), draw(st.integers(1, 24))
    channels = draw(st.sampled_from([None, 1, 2, 3, 4]))
    shape = (h, w) if channels is None else (h, w, channels)
    return {
        "shape": shape,
        "dtype": dtype,
        "seed": draw(st.integers(0, 2**16)),
        "M": draw(homographies()),
        "dsize": (draw(st.integers(1, 24)), draw(st.integers(1, 24))),
        "flags": draw(st.sampled_from(INTERPOLATIONS)) | draw(st.sampled_from([0, cv2.WARP_INVERSE_MAP])),
        "borderMode": draw(st.sampled_from(BORDERS)),
        "options": {
            "filter": draw(st.sampled_from(FILTERS)),
            "texels": draw(st.integers(1, 1024)),
            "alpha": draw(st.floats(0, 32)),
            "lod": draw(st.sampled_from([mipwarp.LOD_AREA, mipwarp.LOD_PAPER])),
        },
    }


def case(shape, dtype, M, dsize, flags, borderMode, **options):
    """A draw of warps(), written out: the form of the cases pinned with @example."""
    return {"shape": shape, "dtype": dtype, "seed": 0, "M": np.asarray(M, np.float64), "dsize": dsize, "flags": flags,
            "borderMode": borderMode,
            "options": {"filter": mipwarp.FILTER_GAUSSIAN, "texels": 32, "alpha": 0.0, "lod": mipwarp.LOD_AREA,
                        **options}}


# Found by the property tests on the commit that added them: a point a hair
# below a texel centre gave NaN with INTER_LANCZOS4 (fixed in 610ffba).
LANCZOS_BELOW_A_TEXEL_CENTRE = case((3, 3), np.float32, [[1, 0, 0], [0, 1, -1e-9], [0, 0, 1]], (3, 3),
                                    cv2.INTER_LANCZOS4 | cv2.WARP_INVERSE_MAP, cv2.BORDER_REPLICATE)
# Found on a fresh clone of 6b5c8c8: a 1x1 uint16 image of 49151 magnified 20x
# with INTER_NEAREST became 49152 (fixed by issue 12).
NEAREST_MAGNIFIED_UINT16 = case((1, 1), np.uint16, np.diag([20.08553692, 33.11545196, 1.0]), (1, 1),
                                cv2.INTER_NEAREST | cv2.WARP_INVERSE_MAP, cv2.BORDER_REPLICATE, texels=57,
                                lod=mipwarp.LOD_PAPER)
# Found by the default profile with mipwarp imported from the source tree: a
# constant uint8 image magnified 2.7x along x with INTER_CUBIC, the border value
# the same constant, became 150 where it is 128 (fixed by issue 12).
CUBIC_MAGNIFIED_AT_A_CONSTANT_BORDER = case((1, 2), np.uint8, np.diag([np.e, 1.0, 1.0]), (2, 1), cv2.INTER_CUBIC,
                                            cv2.BORDER_CONSTANT, texels=1)
# Found by the explore profile: the same with a rotation by 1 radian.
CUBIC_ROTATED_AT_A_CONSTANT_BORDER = case((2, 2), np.uint8, [[np.cos(1), -np.sin(1), 0], [np.sin(1), np.cos(1), 0],
                                                              [0, 0, 1]], (1, 2), cv2.INTER_CUBIC,
                                          cv2.BORDER_CONSTANT, texels=1)


def scale(dtype):
    return float(np.iinfo(dtype).max) if np.issubdtype(dtype, np.integer) else 1.0


def warp(src, w, fill, border_value):
    """The warp of `w` on `src` into a destination pre-filled with `fill`."""
    out_shape = (w["dsize"][1], w["dsize"][0]) + src.shape[2:]
    dst = np.full(out_shape, fill, src.dtype)
    return mipwarp.warpPerspective(src, w["M"], w["dsize"], dst, w["flags"], w["borderMode"], border_value,
                                   **w["options"])


@given(warps(), st.floats(0, 1), st.floats(0, 1))
@example(LANCZOS_BELOW_A_TEXEL_CENTRE, 0.25, 0.25)
def test_shape_dtype_finite_and_in_range(w, border_fraction, fill_fraction):
    src = random_image(w["shape"], w["dtype"], seed=w["seed"])
    border, fill = border_fraction * scale(w["dtype"]), fill_fraction * scale(w["dtype"])
    if np.issubdtype(w["dtype"], np.integer):
        border, fill = round(border), round(fill)
    out = warp(src, w, fill, (border,) * 4)
    assert out.shape == (w["dsize"][1], w["dsize"][0]) + w["shape"][2:]
    assert out.dtype == w["dtype"]
    if np.issubdtype(w["dtype"], np.floating):
        assert np.isfinite(out).all()
        if w["flags"] & cv2.INTER_MAX in CONVEX:
            lo, hi = min(src.min(), border, fill), max(src.max(), border, fill)
            slack = 1e-5 * (hi - lo) + 1e-6
            assert lo - slack <= out.min() and out.max() <= hi + slack


@given(warps(), st.floats(0, 1))
@example(LANCZOS_BELOW_A_TEXEL_CENTRE, 0.25)
@example(NEAREST_MAGNIFIED_UINT16, 0.75)
@example(CUBIC_MAGNIFIED_AT_A_CONSTANT_BORDER, 0.5)
@example(CUBIC_ROTATED_AT_A_CONSTANT_BORDER, 0.5)
def test_constant_image_stays_constant(w, level):
    value = level * scale(w["dtype"])
    if np.issubdtype(w["dtype"], np.integer):
        value = round(value)
    src = np.full(w["shape"], value, w["dtype"])
    out = warp(src, w, value, (value,) * 4)
    # Weights that sum to one up to float rounding; integers round it away.
    tolerance = 0 if np.issubdtype(w["dtype"], np.integer) else 1e-5 * max(value, 1e-3)
    np.testing.assert_allclose(out.astype(np.float64), value, rtol=0, atol=tolerance)


@given(warps())
def test_identity_reproduces_the_source(w):
    src = random_image(w["shape"], w["dtype"], seed=w["seed"])
    out = mipwarp.warpPerspective(src, np.eye(3), (0, 0), None, w["flags"], w["borderMode"], **w["options"])
    np.testing.assert_array_equal(out, src.reshape(out.shape))  # (h, w, 1) comes back (h, w)


@given(warps())
def test_pyramid_and_array_give_the_same_bits_every_time(w):
    src = random_image(w["shape"], w["dtype"], seed=w["seed"])
    pyramid = mipwarp.Mipmap(src)
    first = warp(src, w, 0, (0,) * 4)
    for source in (pyramid, src, pyramid):
        again = mipwarp.warpPerspective(source, w["M"], w["dsize"], np.zeros_like(first), w["flags"],
                                        w["borderMode"], (0,) * 4, **w["options"])
        np.testing.assert_array_equal(again, first)
