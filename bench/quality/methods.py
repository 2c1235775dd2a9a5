"""The methods under test. Each is a function (scene, workdir) -> (image, seconds):
a float32 destination image and the time of one call (the best of a few, for the
in-process methods; see `notes` for what the external ones include)."""
import os
import subprocess
import time

import cv2
import numpy as np

import mipwarp


def best_time(call, repeats=3):
    """The call's result and its best wall time over `repeats` runs."""
    best, out = float("inf"), None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = call()
        best = min(best, time.perf_counter() - t0)
    return out, best


def opencv(interpolation):
    def run(scene, workdir):
        return best_time(lambda: cv2.warpPerspective(scene.texture, scene.M, scene.dsize, flags=interpolation,
                                                     borderMode=scene.border, borderValue=0))
    return run


def ours(**params):
    def run(scene, workdir):
        return best_time(lambda: mipwarp.warpPerspective(scene.texture, scene.M, scene.dsize,
                                                         flags=cv2.INTER_LINEAR, borderMode=scene.border,
                                                         borderValue=0, **params))
    return run


def _write16(path, image):
    cv2.imwrite(path, np.round(np.clip(image, 0, 1) * 65535).astype(np.uint16))


def imagemagick(scene, workdir):
    """ImageMagick's -distort Perspective: EWA resampling with its default
    (Robidoux) cylindrical filter. ImageMagick puts pixel centres at +1/2, so
    the control points are OpenCV's plus 1/2. The time includes reading and
    writing the 16-bit PNGs."""
    src = os.path.join(workdir, f"{scene.name}_im_src.png")
    dst = os.path.join(workdir, f"{scene.name}_im_dst.png")
    if not os.path.exists(src):
        _write16(src, scene.texture)
    w, h = scene.dsize
    to_source = np.linalg.inv(scene.M)
    pairs = []
    for x, y in ((0, 0), (w - 1, 0), (w - 1, h - 1), (0, h - 1)):
        u, v, z = to_source @ np.array([x, y, 1.0])
        pairs.append(f"{u / z + 0.5:.12g},{v / z + 0.5:.12g} {x + 0.5:.12g},{y + 0.5:.12g}")
    virtual = "Tile" if scene.border == cv2.BORDER_WRAP else "Black"
    cmd = ["convert", src, "-virtual-pixel", virtual, "-define", f"distort:viewport={w}x{h}+0+0",
           "-distort", "Perspective", "  ".join(pairs), "-depth", "16", dst]
    _, seconds = best_time(lambda: subprocess.run(cmd, check=True), repeats=1)
    return cv2.imread(dst, cv2.IMREAD_UNCHANGED).astype(np.float32) / 65535, seconds


def homography_jacobian(to_source, xs, ys):
    """Source coordinates and their derivatives d(u, v)/d(x, y) at destination points."""
    p = np.stack([xs, ys, np.ones_like(xs)])
    a, b, c = (np.tensordot(to_source[r], p, 1) for r in range(3))
    u, v = a / c, b / c
    dudx = (to_source[0, 0] - to_source[2, 0] * u) / c
    dudy = (to_source[0, 1] - to_source[2, 1] * u) / c
    dvdx = (to_source[1, 0] - to_source[2, 0] * v) / c
    dvdy = (to_source[1, 1] - to_source[2, 1] * v) / c
    return u, v, dudx, dudy, dvdx, dvdy


def oiio(scene, workdir):
    """OpenImageIO's texture system in anisotropic mode on a maketx MIPmap, the
    derivatives taken from the homography's Jacobian. The time is that of one
    Python call per pixel, so it mostly measures the interpreter."""
    import OpenImageIO as oi
    src = os.path.join(workdir, f"{scene.name}_oiio_src.tif")
    tx = os.path.join(workdir, f"{scene.name}.tx")
    wrap = "periodic" if scene.border == cv2.BORDER_WRAP else "black"
    if not os.path.exists(tx):
        cv2.imwrite(src, scene.texture)
        subprocess.run(["maketx", src, "-o", tx, "--wrap", wrap, "-d", "float"], check=True,
                       stdout=subprocess.DEVNULL)
    th, tw = scene.texture.shape
    w, h = scene.dsize
    ys, xs = np.mgrid[0:h, 0:w].astype(np.float64)
    u, v, dudx, dudy, dvdx, dvdy = homography_jacobian(np.linalg.inv(scene.M), xs, ys)
    s, t = (u + 0.5) / tw, (v + 0.5) / th
    ds = np.stack([s, t, dudx / tw, dvdx / th, dudy / tw, dvdy / th], -1).reshape(-1, 6).tolist()
    ts = oi.TextureSystem()
    opt = oi.TextureOpt()
    opt.mipmode = oi.MipMode.Aniso
    opt.swrap = opt.twrap = oi.Wrap.Periodic if scene.border == cv2.BORDER_WRAP else oi.Wrap.Black

    def call():
        return np.array([ts.texture(tx, opt, *d, 1)[0] for d in ds], np.float32).reshape(h, w)
    return best_time(call, repeats=1)
