"""mipwarp.patch_cv2: inside the block cv2's warps are mipwarp's with the
block's filter options, outside (after it, in other threads) cv2's own; blocks
nest and run in several threads at once; cv2's functions come back whole."""

import threading

import cv2
import numpy as np
import pytest

import mipwarp

IMG = (np.random.default_rng(5).random((96, 128, 3)) * 255).astype(np.uint8)
A = np.array([[0.3, 0.05, 2.0], [-0.04, 0.3, 1.0]])  # a 3.3x shrink: filtered, unlike cv2's
H = np.array([[0.3, 0.02, 1.0], [0.01, 0.35, 2.0], [0.0005, 0.0002, 1.0]])
SIZE = (40, 30)
OWN = {name: getattr(cv2, name) for name in ("warpAffine", "warpPerspective")}


def warps():
    return cv2.warpAffine(IMG, A, SIZE), cv2.warpPerspective(IMG, H, SIZE, flags=cv2.INTER_LINEAR)


def expected(**options):
    return (mipwarp.warpAffine(IMG, A, SIZE, **options),
            mipwarp.warpPerspective(IMG, H, SIZE, flags=cv2.INTER_LINEAR, **options))


def same(got, want):
    return all(np.array_equal(g, w) for g, w in zip(got, want))


def test_inside_the_block_cv2s_warps_are_mipwarps_and_after_it_cv2s_own():
    plain = warps()
    assert not same(plain, expected())  # a shrink: filtering shows
    with mipwarp.patch_cv2():
        assert same(warps(), expected())
    assert same(warps(), plain)
    assert all(getattr(cv2, name) is f for name, f in OWN.items())


def test_blocks_nest_and_each_sees_its_own_filter():
    with mipwarp.patch_cv2(filter=mipwarp.FILTER_TRILINEAR):
        assert same(warps(), expected(filter=mipwarp.FILTER_TRILINEAR))
        with mipwarp.patch_cv2(filter=mipwarp.FILTER_EWA, texels=16):
            assert same(warps(), expected(filter=mipwarp.FILTER_EWA, texels=16))
        assert same(warps(), expected(filter=mipwarp.FILTER_TRILINEAR))
    assert all(getattr(cv2, name) is f for name, f in OWN.items())


def test_an_exception_leaves_the_block_and_cv2s_own_warps_are_back():
    with pytest.raises(ZeroDivisionError):
        with mipwarp.patch_cv2(filter=mipwarp.FILTER_EWA):
            1 / 0
    assert all(getattr(cv2, name) is f for name, f in OWN.items())


def test_threads_each_see_their_own_block_and_the_others_cv2s_own():
    # Three threads meet at a barrier with their blocks open (one has none) and warp at once; each
    # finishes only when all have warped, so their blocks overlap in time.
    plain = warps()
    filters = [mipwarp.FILTER_TRILINEAR, mipwarp.FILTER_EWA, None]
    results, met, done = {}, threading.Barrier(3), threading.Barrier(3)

    def run(k):
        def body():
            met.wait(timeout=60)
            results[k] = warps()
            done.wait(timeout=60)
        if filters[k] is None:
            body()
        else:
            with mipwarp.patch_cv2(filter=filters[k]):
                body()

    threads = [threading.Thread(target=run, args=(k,)) for k in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert same(results[0], expected(filter=mipwarp.FILTER_TRILINEAR))
    assert same(results[1], expected(filter=mipwarp.FILTER_EWA))
    assert same(results[2], plain)
    assert all(getattr(cv2, name) is f for name, f in OWN.items())


def test_a_replacement_made_inside_the_block_is_left_in_place(monkeypatch):
    def theirs(*args, **kwargs):
        return "theirs"
    with mipwarp.patch_cv2():
        monkeypatch.setattr(cv2, "warpAffine", theirs)
    assert cv2.warpAffine is theirs and cv2.warpPerspective is OWN["warpPerspective"]


def test_albumentations_warps_through_mipwarp_inside_the_block(monkeypatch):
    A_ = pytest.importorskip("albumentations")
    calls = []
    own = mipwarp.warpAffine
    monkeypatch.setattr(mipwarp, "warpAffine", lambda *a, **k: calls.append(k) or own(*a, **k))
    shrink = A_.Affine(scale=0.4, p=1.0)
    outside = shrink(image=IMG)["image"]
    assert calls == []
    with mipwarp.patch_cv2(filter=mipwarp.FILTER_EWA):
        inside = shrink(image=IMG)["image"]
    assert calls and all(k.get("filter") == mipwarp.FILTER_EWA for k in calls)
    assert inside.shape == outside.shape and inside.dtype == outside.dtype and not np.array_equal(inside, outside)
