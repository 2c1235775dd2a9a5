"""The methods under test.

In-process methods (cv2's warps and recipes, mipwarp) are functions scene ->
image, a float32 destination image, timed by `median_times` (one call of each
in turn, repeated, medians). External tools are functions (scene, workdir) ->
(image, seconds), timed by themselves (see each one's notes for what the time
includes).
"""
import os
import subprocess
import time

import cv2
import numpy as np

import mipwarp


def best_time(call, repeats=3):
    """The call's result and its best wall time over `repeats` runs (the external tools)."""
    best, out = float("inf"), None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = call()
        best = min(best, time.perf_counter() - t0)
    return out, best


def median_times(calls, repeats):
    """Median time of each zero-argument call in `calls` (label -> call), in one
    process: each round calls every one once, starting one further along each
    round, so that a slow spell of a shared machine falls on all alike. The
    time is the process's CPU time (time.process_time, every thread's), which
    on one thread is the call's wall time on an idle machine; the wall time on
    a loaded one adds the time the process waits for a core, more for the
    calls long enough to be preempted (3x on a 2-core machine at load 14)."""
    labels = list(calls)
    seconds = {label: [] for label in labels}
    for r in range(repeats):
        for i in range(len(labels)):
            label = labels[(r + i) % len(labels)]
            t0 = time.process_time()
            calls[label]()
            seconds[label].append(time.process_time() - t0)
    return {label: float(np.median(s)) for label, s in seconds.items()}


def opencv(interpolation):
    def run(scene):
        return cv2.warpPerspective(scene.texture, scene.M, scene.dsize, flags=interpolation,
                                   borderMode=scene.border, borderValue=0)
    return run


def ours(**params):
    def run(scene):
        return mipwarp.warpPerspective(scene.texture, scene.M, scene.dsize, flags=cv2.INTER_LINEAR,
                                       borderMode=scene.border, borderValue=0, **params)
    return run


def supersample(k):
    """cv2's antialiasing recipe: warpPerspective(INTER_LINEAR) at k times the
    destination's size, then resize(INTER_AREA) back. Destination pixel x
    covers the large image's pixels kx .. kx + k - 1, centred at kx + (k - 1) / 2,
    so the matrix is composed with that scale."""
    scale = np.array([[k, 0, (k - 1) / 2], [0, k, (k - 1) / 2], [0, 0, 1.0]])

    def run(scene):
        w, h = scene.dsize
        big = cv2.warpPerspective(scene.texture, scale @ scene.M, (k * w, k * h), flags=cv2.INTER_LINEAR,
                                  borderMode=scene.border, borderValue=0)
        return cv2.resize(big, (w, h), interpolation=cv2.INTER_AREA)
    return run


def median_scale(M, dsize, step=8):
    """The median footprint scale of a warp: sqrt |det J| (the side of a square
    footprint of the same area, in source texels per destination pixel) of the
    destination -> source map, at the centres of every step-th destination
    pixel in x and y (a grid of the whole destination; a sparse one costs little
    and moves the median by nothing that changes a pyramid level)."""
    w, h = dsize
    H = np.linalg.inv(M)
    ys, xs = np.mgrid[0:h:step, 0:w:step].astype(np.float64)
    c = H[2, 0] * xs + H[2, 1] * ys + H[2, 2]
    # det J of (x, y) -> (u, v) for a homography is det H / c^3.
    return float(np.median(np.sqrt(np.abs(np.linalg.det(H) / c ** 3))))


def pyramid_levels(M, dsize):
    """L = floor(log2) of the median footprint scale, at least 0: the coarsest
    pyramid level at which the median pixel still covers a texel."""
    # The guard keeps an exact 4x shrink (log2 = 1.9999999999999998) at level 2.
    return max(0, int(np.floor(np.log2(median_scale(M, dsize)) + 1e-9)))


def pyramid_linear(scene):
    """cv2's other recipe: pyrDown to level pyramid_levels(M), then
    warpPerspective(INTER_LINEAR) from that level. pyrDown's pixel i is centred
    on its input's pixel 2i, so level L's coordinates are the source's over 2^L
    and the matrix is M diag(2^L, 2^L, 1)."""
    levels = pyramid_levels(scene.M, scene.dsize)
    image = scene.texture
    for _ in range(levels):
        image = cv2.pyrDown(image)
    to_level = np.diag([2.0 ** levels, 2.0 ** levels, 1.0])
    return cv2.warpPerspective(image, scene.M @ to_level, scene.dsize, flags=cv2.INTER_LINEAR,
                               borderMode=scene.border, borderValue=0)


def _write16(path, image):
    cv2.imwrite(path, np.round(np.clip(image, 0, 1) * 65535).astype(np.uint16))


def imagemagick_distort(scene):
    """The arguments of ImageMagick's -distort Perspective for the scene: its
    border, viewport and control points. ImageMagick puts pixel centres at
    +1/2, so the control points are OpenCV's plus 1/2."""
    w, h = scene.dsize
    to_source = np.linalg.inv(scene.M)
    pairs = []
    for x, y in ((0, 0), (w - 1, 0), (w - 1, h - 1), (0, h - 1)):
        u, v, z = to_source @ np.array([x, y, 1.0])
        pairs.append(f"{u / z + 0.5:.12g},{v / z + 0.5:.12g} {x + 0.5:.12g},{y + 0.5:.12g}")
    virtual = "Tile" if scene.border == cv2.BORDER_WRAP else "Black"
    return ["-virtual-pixel", virtual, "-define", f"distort:viewport={w}x{h}+0+0",
            "-distort", "Perspective", "  ".join(pairs)]


def imagemagick(scene, workdir):
    """ImageMagick's -distort Perspective: EWA resampling with its default
    (Robidoux) cylindrical filter. The time includes reading and writing the
    16-bit PNGs."""
    src = os.path.join(workdir, f"{scene.name}_im_src.png")
    dst = os.path.join(workdir, f"{scene.name}_im_dst.png")
    if not os.path.exists(src):
        _write16(src, scene.texture)
    cmd = ["convert", src, *imagemagick_distort(scene), "-depth", "16", dst]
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
