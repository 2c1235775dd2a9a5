"""The repros of issue 12 against cv2: how many pixels differ, or what comes out.

    python bench/cv2_parity.py            # the installed mipwarp
    python bench/cv2_parity.py DIR        # a mipwarp package in DIR (e.g. main's, for the before column)

The numbers of docs/cv2_parity.md's last table.
"""

import sys

if len(sys.argv) > 1:
    sys.path.insert(0, sys.argv[1])

import cv2  # noqa: E402
import numpy as np  # noqa: E402

import mipwarp  # noqa: E402


def show(name, f):
    try:
        print(f"{name}: {f()}")
    except Exception as e:  # a refused call is a result here
        print(f"{name}: raises {type(e).__name__}: {str(e).splitlines()[0][:70]}")


def versus_cv2(mw, cv, *args, **kwargs):
    d = mw(*args, **kwargs) != cv(*args, **kwargs)
    d = d.any(axis=2) if d.ndim == 3 else d
    return f"{int(d.sum())} of {d.size} pixels differ from cv2"


def scale_about(s, c):
    return np.array([[s, 0, c * (1 - s)], [0, s, c * (1 - s)], [0, 0, 1.0]])


def main():
    print(mipwarp.__file__, "cv2", cv2.__version__, "IPP", cv2.ipp.useIPP())
    rng = np.random.default_rng(0)
    img = (rng.random((40, 50, 3)) * 255).astype(np.uint8)
    cell = cv2.getPerspectiveTransform(np.float32([[20, 0], [30, 0], [30, 10], [20, 10]]),
                                       np.float32([[20, 0], [30, 0], [29, 16], [29, 16]]))
    for M, name in ((cell, "GridElasticDeform M"), (np.zeros((3, 3)), "zero M"),
                    (np.array([[1, 2, 3], [2, 4, 6], [0, 0, 1.0]]), "rank-2 M")):
        for flags in (cv2.INTER_NEAREST, cv2.INTER_LINEAR, cv2.INTER_NEAREST | cv2.WARP_INVERSE_MAP):
            show(f"1. {name}, flags {flags}",
                 lambda: versus_cv2(mipwarp.warpPerspective, cv2.warpPerspective, img, M, (50, 40), flags=flags))
    show("1. warpAffine rank-1",
         lambda: versus_cv2(mipwarp.warpAffine, cv2.warpAffine, img, np.array([[1.0, 2, 0], [2, 4, 0]]), (50, 40)))

    mask = rng.choice(np.array([0, 64, 128, 192], np.uint8), (100, 100))
    S = scale_about(0.99, 50)

    def labels():
        out = mipwarp.warpPerspective(mask, S, (100, 100), flags=cv2.INTER_NEAREST)
        return (f"{len(np.unique(out))} values, {int((~np.isin(out, [0, 64, 128, 192])).sum())} pixels not a label; "
                + versus_cv2(mipwarp.warpPerspective, cv2.warpPerspective, mask, S, (100, 100),
                             flags=cv2.INTER_NEAREST))
    show("3. label map scaled by 0.99", labels)
    src = (rng.random((40, 40)) * 255).astype(np.uint8)
    for ipp in (True, False):
        cv2.ipp.setUseIPP(ipp)
        for name, mw, cv, M in (("warpPerspective", mipwarp.warpPerspective, cv2.warpPerspective, scale_about(1.2, 10)),
                                ("warpAffine", mipwarp.warpAffine, cv2.warpAffine, scale_about(1.2, 10)[:2])):
            show(f"3. nearest, scale 1.2 about 10, {name}, IPP {ipp}",
                 lambda: versus_cv2(mw, cv, src, M, (40, 40), flags=cv2.INTER_NEAREST))
    cv2.ipp.setUseIPP(True)

    R = cv2.getRotationMatrix2D((255.5, 255.5), 30, 1.0)
    show("4. float64 ones rotated 30 degrees", lambda: "{} pixels != 1".format(
        int((mipwarp.warpAffine(np.ones((512, 512)), R, (512, 512), borderMode=cv2.BORDER_REPLICATE) != 1).sum())))
    shift = np.array([[1.0, 0, 3], [0, 1, -2]])
    show("5. int16", lambda: versus_cv2(mipwarp.warpAffine, cv2.warpAffine, img[:, :, 0].astype(np.int16) - 100,
                                        shift, (50, 40)))
    six = (rng.random((40, 50, 6)) * 255).astype(np.uint8)
    show("5. 6 channels", lambda: versus_cv2(mipwarp.warpAffine, cv2.warpAffine, six, shift, (50, 40)))

    noise = (rng.random((64, 64)) * 255).astype(np.uint8)
    H = np.array([[2.2, 0.3, -5], [-0.2, 2.0, -3], [0.001, 0.0008, 1]])
    for flags in (cv2.INTER_NEAREST, cv2.INTER_LINEAR, cv2.INTER_CUBIC, cv2.INTER_LANCZOS4):
        def magnified():
            a = mipwarp.warpPerspective(noise, H, (120, 120), None, flags, cv2.BORDER_CONSTANT, (255,) * 3)
            b = cv2.warpPerspective(noise, H, (120, 120), None, flags, cv2.BORDER_CONSTANT, (255,) * 3)
            d = np.abs(a.astype(int) - b)
            return f"max difference {d.max()}, {int((d > 1).sum())} pixels by more than 1"
        show(f"6. 64x64 noise magnified, border 255, flags {flags}", magnified)
    c07 = np.full((16, 16), 0.7, np.float32)
    T = np.array([[1, 0, 0.3], [0, 1, 0.5], [0, 0, 1.0]])
    for flags in (cv2.INTER_CUBIC, cv2.INTER_LANCZOS4):
        show(f"6. float32 0.7, border 0.7, shifted (0.3, 0.5), flags {flags}", lambda: "values {}".format(np.unique(
            mipwarp.warpPerspective(c07, T, (16, 16), None, flags | cv2.WARP_INVERSE_MAP, cv2.BORDER_CONSTANT, 0.7))))


if __name__ == "__main__":
    main()
