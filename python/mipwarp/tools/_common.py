"""What the Python tools share, mirroring ``samples/tools.hpp``: the names on
their command lines, the rectifying homography, the source as the filters read
it (premultiplied where it has alpha), the warp call and the way a tool fails
(one line on stderr, exit code 1)."""

from __future__ import annotations

import argparse
import math
import os
import re
import sys
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

import mipwarp

from . import need
from ._io import (ASSOCIATED, MAX_PIXELS, NO_ALPHA, UNASSOCIATED, ToolError, ToolErrors, alpha_storage,
                  check_writable, color_space, pyramid_of, read_levels, remove_stale_temporaries)

cv2 = need("cv2")

#: Every filter, in the order of the montage: mipwarp's three, then cv2's own warp as the aliased baseline.
FILTERS = {"gaussian": mipwarp.FILTER_GAUSSIAN, "trilinear": mipwarp.FILTER_TRILINEAR,
           "ewa": mipwarp.FILTER_EWA, "linear": None}
BORDERS = {"constant": mipwarp.BORDER_CONSTANT, "replicate": mipwarp.BORDER_REPLICATE,
           "reflect": mipwarp.BORDER_REFLECT, "reflect101": mipwarp.BORDER_REFLECT_101,
           "wrap": mipwarp.BORDER_WRAP, "transparent": mipwarp.BORDER_TRANSPARENT}
DEPTHS = {"same": None, "uint8": "uint8", "uint16": "uint16", "half": "half", "float": "float"}


class _Formatter(argparse.HelpFormatter):
    """Fills the description and epilog paragraph by paragraph, keeping a
    paragraph indented by two spaces (an example's command line) as it is."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        return "\n\n".join(p if p.startswith("  ") else super(_Formatter, self)._fill_text(p, width, indent)
                           for p in text.split("\n\n"))


_NUMBER_LIST = re.compile(r"^-[0-9.]")


class Parser(argparse.ArgumentParser):
    """argparse with the tools' one-line errors and exit code 1, --version, and
    after the options an example (the arguments after the program's name)."""

    def __init__(self, prog: str, description: str, example: str, epilog: str = ""):
        super().__init__(prog=prog, description=description, formatter_class=_Formatter,
                         epilog=(epilog + "\n\n" if epilog else "") + f"example:\n\n  {prog} {example}")
        self.add_argument("--version", action="version", version=f"%(prog)s {mipwarp.__version__}")
        # A value that starts with a minus sign is a value, not an option, when it
        # is a list of numbers (--homography -1,0,399,...; argparse alone takes
        # only one number so), as the C++ twins read it.
        self._negative_number_matcher = _NUMBER_LIST

    def error(self, message: str):
        self.exit(1, f"{self.prog}: error: {message} (see --help)\n")


def add_image_arguments(p: argparse.ArgumentParser, name: str, what: str) -> None:
    """The two positional arguments of a one-image tool: the source (`name`,
    shown in capitals; `what` it is), then OUTPUT."""
    p.add_argument(name, metavar=name.upper(),
                   help=f"{what}: any file OpenImageIO reads (a .tx uses its MIP levels)")
    p.add_argument("output", metavar="OUTPUT", help="the result; its extension chooses the format")


def add_filter(p: argparse.ArgumentParser, montage: bool = False) -> None:
    """--filter: one of FILTERS, or with `montage` also "all"."""
    names = "gaussian, trilinear, ewa, linear (cv2's warp, unfiltered)"
    if montage:
        names += ", or all for a labelled montage of every filter side by side"
    table = {**FILTERS, "all": None} if montage else FILTERS
    p.add_argument("--filter", default="gaussian", type=choice(table, "filter"), metavar="NAME",
                   help=names + "; default %(default)s")


def add_border(p: argparse.ArgumentParser, source: str) -> None:
    """--border and --border-value; `source` names the input in the help (INPUT)."""
    p.add_argument("--border", default="constant", type=choice(BORDERS, "border"), metavar="MODE",
                   help="constant, replicate, reflect, reflect101, wrap or transparent; default %(default)s")
    p.add_argument("--border-value", default="0", metavar="V",
                   help=f"value outside {source} with constant border: one number, or one per channel; "
                        "default %(default)s")


def add_common_tail(p: argparse.ArgumentParser, source: str) -> None:
    """The options every tool ends with (--texels, --depth), as samples/tools.hpp's parseCommandLine adds them."""
    p.add_argument("--texels", type=texels, default=32, metavar="M",
                   help="texel budget per pixel of the gaussian filter, in [1, 1024]; default %(default)s")
    p.add_argument("--depth", default="same", type=choice(DEPTHS, "bit depth"), metavar="FORMAT",
                   help=f"output bit depth: same (as {source}), uint8, uint16, half or float; default %(default)s")
    p.add_argument("--max-pixels", type=max_pixels, default=MAX_PIXELS, metavar="N",
                   help=f"refuse {source} where its header claims more pixels (a decompression bomb); 0 for no "
                        "limit; default %(default)s (16384x16384)")
    p.add_argument("--linear-light", action=argparse.BooleanOptionalAction, default=None,
                   help=f"filter in linear light: decode {source}'s sRGB codes, average light, encode the result "
                        "(the default for 8- and 16-bit files whose metadata says sRGB or names no colour space; "
                        "float files such as OpenEXR are linear already); --no-linear-light averages the codes "
                        "as they are stored, as cv2's warp does")


def add_overwrite(p: argparse.ArgumentParser, source: str) -> None:
    p.add_argument("--overwrite", action="store_true", help=f"replace OUTPUT if it exists (never {source})")


def prepare_output(output: str, source: str, overwrite: bool) -> None:
    """Raises unless `output` may be written: it is not `source` (never, not
    even with `overwrite`), it does not exist unless `overwrite`, and its
    folder takes it. Then removes the temporaries a killed run left for it.
    Call it before any work (as samples/tools.hpp's prepareOutput)."""
    if os.path.exists(output) and os.path.exists(source) and os.path.samefile(output, source):
        raise ToolError(f"the output '{output}' is the input: the tools never overwrite their input")
    if os.path.lexists(output) and not overwrite:
        raise ToolError(f"the output '{output}' exists: give --overwrite to replace it")
    check_writable(output)
    remove_stale_temporaries([output])


def choice(table: dict, what: str) -> Callable[[str], str]:
    """An argparse type accepting the keys of `table`, with the tools' message otherwise."""
    def check(name: str) -> str:
        if name not in table:
            raise argparse.ArgumentTypeError(f"unknown {what} '{name}': use {', '.join(table)}")
        return name
    return check


def texels(text: str) -> int:
    """--texels: the texel budget, in [1, 1024]; out of it, a ToolError in the C++ twins' words."""
    n = int(text)  # argparse's "invalid texels value" for what is no whole number
    if not 1 <= n <= 1024:
        raise ToolError(f"--texels {n}: the texel budget must be in [1, 1024]")
    return n


def max_pixels(text: str) -> int:
    """--max-pixels: a count of pixels, 0 for no limit."""
    if not text.isdigit():
        raise argparse.ArgumentTypeError(f"'{text}' is not a count of pixels: give a whole number, 0 for no limit")
    return int(text)


def numbers(text: str, what: str) -> list[float]:
    """A comma-separated list of finite numbers."""
    values = []
    for item in text.split(","):
        try:
            v = float(item)
        except ValueError:
            raise ToolError(f"bad {what} '{text}': '{item}' is not a number") from None
        if not math.isfinite(v):
            raise ToolError(f"bad {what} '{text}': '{item}' is not a number")
        values.append(v)
    return values


def parse_size(text: str) -> tuple[int, int]:
    """"WxH" as (W, H); one side may be 0 for "from the other and the aspect ratio"."""
    w, sep, h = text.partition("x")
    try:
        size = (int(w or 0), int(h))
    except ValueError:
        size = (-1, -1)
    if not sep or min(size) < 0 or size == (0, 0):
        raise ToolError(f"bad size '{text}': use WxH, e.g. 640x480 (one side may be 0 to keep the aspect ratio)")
    if max(size) > 65536:
        raise ToolError(f"bad size '{text}': each side may be at most 65536")
    return size


def border_value(text: str) -> tuple[float, float, float, float]:
    """One number for every channel, or one per channel."""
    v = numbers(text, "border value")
    if len(v) > 4:
        raise ToolError(f"bad border value '{text}': at most 4 numbers")
    return tuple(v * 4)[:4] if len(v) == 1 else tuple(v + [0.0] * (4 - len(v)))


def parse_corners(text: str) -> np.ndarray:
    """"x0,y0,...,x3,y3" clockwise from top-left as a 4x2 array; the quad must be convex."""
    v = numbers(text, "corner list")
    if len(v) != 8:
        raise ToolError(f"bad corner list '{text}': need 8 numbers x0,y0,x1,y1,x2,y2,x3,y3, got {len(v)}")
    c = np.array(v, dtype=np.float64).reshape(4, 2)
    for i in range(4):  # clockwise on screen (y down): every turn's cross product is positive
        a, b = c[(i + 1) % 4] - c[i], c[(i + 2) % 4] - c[(i + 1) % 4]
        if not a[0] * b[1] - a[1] * b[0] > 0:
            raise ToolError(f"bad corner list '{text}': the corners must form a convex quad, clockwise from "
                            "top-left (top-left, top-right, bottom-right, bottom-left)")
    return c


def _length(v) -> float:
    """|v| as cv::norm computes it, so that the twins round the same sizes alike."""
    return math.sqrt(v[0] * v[0] + v[1] * v[1])


def _det(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
    """det[a b c] of three image points as homogeneous (x, y, 1): (a x b) . c."""
    return (a[1] - b[1]) * c[0] + (b[0] - a[0]) * c[1] + (a[0] * b[1] - a[1] * b[0])


#: The focal lengths, in photo diagonals, at which the corners are believed to fix a camera's (an ultra-wide
#: phone lens is 0.3, a long telephoto 20): outside, the estimate is ill-conditioned (a pair of edges parallel
#: in the photo leaves it unfixed, a near-affine quad nearly so) and a normal lens, one diagonal, is assumed.
FOCAL_RANGE = (0.3, 20.0)


def page_aspect(c: np.ndarray, photo: tuple[int, int]) -> float:
    """Width over height of the rectangle the quad images, for a camera of square
    pixels with its principal point at the photo's centre: Zhang and He,
    "Whiteboard scanning and image enhancement" (Digital Signal Processing 17,
    2007), its pose and aspect ratio of a rectangle: the edges' vanishing
    directions n2, n3 from the corners, the focal length from their right
    angle, the ratio from their lengths through K^-1 (docs/samples.md).
    Where the corners hardly fix the focal length (outside FOCAL_RANGE: a pair of
    edges parallel in the photo, a near-affine quad), a normal lens (one
    diagonal) is assumed, which for an affine quad is the ratio of its edges;
    where they admit no such camera (f^2 < 0), the mean of opposite edges. As samples/tools.cpp's pageAspect,
    operation for operation."""
    m1, m2, m4, m3 = (np.array([p[0], p[1]], dtype=np.float64) for p in c)  # theirs: TL, TR, BL, BR
    k2 = _det(m1, m4, m3) / _det(m2, m4, m3)
    k3 = _det(m1, m4, m2) / _det(m3, m4, m2)
    u0, v0 = (photo[0] - 1) * 0.5, (photo[1] - 1) * 0.5  # pixel centres at integers
    # n2, n3: the rectangle's edge directions, homogeneous; then K^-1 n but for the 1/f of x and y.
    n2 = (k2 * m2[0] - m1[0], k2 * m2[1] - m1[1], k2 - 1.0)
    n3 = (k3 * m3[0] - m1[0], k3 * m3[1] - m1[1], k3 - 1.0)
    a2 = (n2[0] - u0 * n2[2], n2[1] - v0 * n2[2])
    a3 = (n3[0] - u0 * n3[2], n3[1] - v0 * n3[2])
    diagonal = _length(photo)
    low, high = FOCAL_RANGE[0] * diagonal, FOCAL_RANGE[1] * diagonal
    # A vanishing point |a| / |n_z| pixels from the principal point, farther than `high`, is at infinity: f unfixed.
    unfixed = abs(n2[2]) * high <= _length(a2) or abs(n3[2]) * high <= _length(a3)
    f2 = diagonal * diagonal if unfixed else -(a2[0] * a3[0] + a2[1] * a3[1]) / (n2[2] * n3[2])  # right angles
    if f2 < 0:  # no camera
        return (_length(c[1] - c[0]) + _length(c[2] - c[3])) / (_length(c[3] - c[0]) + _length(c[2] - c[1]))
    if not low * low <= f2 <= high * high:
        f2 = diagonal * diagonal
    w2 = (a2[0] * a2[0] + a2[1] * a2[1]) / f2 + n2[2] * n2[2]
    h2 = (a3[0] * a3[0] + a3[1] * a3[1]) / f2 + n3[2] * n3[2]
    return math.sqrt(w2 / h2)


def rectified_size(c: np.ndarray, photo: tuple[int, int], requested: tuple[int, int] = (0, 0)) -> tuple[int, int]:
    """The output size for the corners in a photo of `photo` = (w, h): the page's
    aspect ratio (page_aspect), at the scale where neither the longer of the top
    and bottom edges nor the longer of the sides is shrunk; a 0 in `requested`
    is filled in from the other side and that ratio."""
    if requested[0] > 0 and requested[1] > 0:
        return requested
    ratio = page_aspect(c, photo)
    # round half away from zero, as C++'s lround
    rnd = lambda x: max(1, int(math.floor(x + 0.5)))  # noqa: E731
    if requested[0] > 0:
        return requested[0], rnd(requested[0] / ratio)
    if requested[1] > 0:
        return rnd(requested[1] * ratio), requested[1]
    w = max(_length(c[1] - c[0]), _length(c[2] - c[3]))
    h = max(_length(c[3] - c[0]), _length(c[2] - c[1]))
    w = max(w, h * ratio)
    return rnd(w), rnd(w / ratio)


def rectify_homography(c: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """The homography taking the corners to the outer corners of a `size` image,
    (-0.5, -0.5) ... (w - 0.5, h - 0.5): pixel centres are at integers."""
    w, h = size[0] - 0.5, size[1] - 0.5
    to = np.array([[-0.5, -0.5], [w, -0.5], [w, h], [-0.5, h]], np.float32)
    return cv2.getPerspectiveTransform(c.astype(np.float32), to, solveMethod=cv2.DECOMP_LU)


def top_of(dtype: np.dtype) -> float:
    """The largest value of a dtype's pixels as the tools read them: 255, 65535, or 1 for floats."""
    return {np.dtype(np.uint8): 255.0, np.dtype(np.uint16): 65535.0}.get(np.dtype(dtype), 1.0)


@dataclass
class Source:
    """An image a tool warps, as its filters must read it (samples/tools.hpp's Source).

    Where the file has alpha, colour is filtered premultiplied (associated), so
    that colour under alpha 0 does not bleed into the pixels beside it: the
    pyramid holds c a / max and a in float32 (float64 for a float64 file),
    computed in float64 and rounded once; a file that stores alpha
    premultiplied (OpenEXR) is only converted. Without alpha the pyramid holds
    the file's pixels."""
    pyramid: mipwarp.Mipmap  # the file's own MIP levels, or built from level 0
    level0: np.ndarray       # its level 0, which cv2 warps for the linear filter
    format: str              # the file's pixel format
    dtype: np.dtype          # the dtype the file's pixels read as, the result's
    alpha: int = -1          # the alpha channel, or -1
    levels: int = 1          # MIP levels in the file
    linear: bool = False     # the pyramid holds the levels decoded to linear light (mipwarp.toLinearLight)
    light: str = "as stored"  # how the pixels are filtered and why, for the report


#: Rows of an image converted to float64 at a time (_in_float64): no image-sized float64 copy.
_ROWS = 64


def _in_float64(src: np.ndarray, dtype: np.dtype, op: Callable[[np.ndarray], None]) -> np.ndarray:
    """op(block) on float64 blocks of rows of `src`, each then converted to
    `dtype` (integers rounded half to even and saturated): samples/tools.cpp's
    inDouble, whose convertTo rounds so, and the same operations in the same order."""
    out = np.empty(src.shape, dtype)
    for y in range(0, src.shape[0], _ROWS):
        d = src[y:y + _ROWS].astype(np.float64)
        op(d)
        if np.issubdtype(dtype, np.integer):
            np.clip(np.rint(d, out=d), 0, np.iinfo(dtype).max, out=d)
        out[y:y + _ROWS] = d
    return out


def _premultiplied(level: np.ndarray, alpha: int, multiply: bool) -> np.ndarray:
    """Colour times alpha over the dtype's largest value, rounded once to
    float32 (float64 for a float64 file): what the filters average where there is alpha."""
    colour, top = [k for k in range(level.shape[2]) if k != alpha], top_of(level.dtype)

    def multiplied(d: np.ndarray) -> None:
        if multiply:
            d[..., colour] = d[..., colour] * d[..., alpha:alpha + 1] / top
    return _in_float64(level, np.float64 if level.dtype == np.float64 else np.float32, multiplied)


def _names_srgb(name: str) -> bool:
    """Whether a colour space's name is sRGB's encoding ("sRGB", OpenImageIO 3's
    "srgb_rec709_scene"), not a linear one ("lin_srgb", "Linear") or another."""
    return "srgb" in name.lower() and "lin" not in name.lower()


def _linear_light_for(light: bool | None, path: str, dtype: np.dtype, alpha, channels: int) -> tuple[bool, str]:
    """Whether a file's levels are decoded to linear light (`light`: the flag, None for the file's
    metadata), and the report's words for why: samples/tools.cpp's linearLightFor."""
    if light is False:
        return False, "sRGB codes averaged as they are (--no-linear-light)"
    codes = dtype in (np.uint8, np.uint16)
    alpha_last = alpha.channel < 0 or (alpha.channel == channels - 1 and channels in (2, 4) and alpha.unassociated)
    refusal = ("its pixels are floats, linear light already" if not codes else
               "its alpha is not the last of 2 or 4 channels stored unassociated" if not alpha_last else None)
    if light:
        if refusal:
            raise ToolError(f"--linear-light decodes sRGB codes, but '{path}': {refusal}")
        return True, "linear light (--linear-light)"
    if refusal:
        return False, f"as stored: {refusal}"
    space = color_space(path)
    if not space:
        return True, "linear light (no colour space in the file: sRGB assumed)"
    if _names_srgb(space):
        return True, f"linear light (the file says {space})"
    return False, f"as stored (the file says {space}, not sRGB)"


def read_source(path: str, max_pixels: int = MAX_PIXELS, linear_light: bool | None = None) -> Source:
    """Reads `path` into a Source; raises ToolError as _io.read_image does (beyond `max_pixels` too).

    In linear light (`linear_light`; None decides from the file as samples/tools.hpp's readSource
    does) every level is decoded by mipwarp.toLinearLight, which premultiplies colour by alpha in
    linear light; the file's own MIP levels are decoded alike."""
    levels, fmt, alpha = read_levels(path, max_pixels)
    dtype = levels[0].dtype
    linear, why = _linear_light_for(linear_light, path, dtype, alpha, levels[0].shape[2])
    if linear:
        levels = [mipwarp.toLinearLight(level) for level in levels]
    elif alpha.channel >= 0:
        levels = [_premultiplied(level, alpha.channel, alpha.unassociated) for level in levels]
    return Source(pyramid_of(levels, path), levels[0], fmt, dtype, alpha.channel, len(levels), linear, why)


def pyramid_top(source: Source) -> float:
    """The largest value of a Source's pyramid: top_of(dtype), or the linear working type's (65535 or 1)."""
    return top_of(source.level0.dtype) if source.linear else top_of(source.dtype)


def warp(source: Source, M: np.ndarray, size: tuple[int, int], filter: str = "gaussian", texels: int = 32,
         border: str = "constant", value: Sequence[float] = (0, 0, 0, 0)) -> np.ndarray:
    """Warps with M (source to destination) into a new (h, w, c) array of `size` = (w, h), in the
    pyramid's dtype (premultiplied where the source has alpha: see stored). cv2 warps level 0 for
    the linear filter, mipwarp the pyramid otherwise. BORDER_TRANSPARENT leaves zeros; a constant
    border's colour is premultiplied by its alpha as the source is."""
    if source.linear:
        value = mipwarp.linearLightValue(tuple(value), source.dtype, source.level0.shape[2])
    elif 0 <= source.alpha < 4:
        value = [v * value[source.alpha] / top_of(source.dtype) if k != source.alpha else v
                 for k, v in enumerate(value)]
    dst = np.zeros((size[1], size[0], source.level0.shape[2]), source.level0.dtype)
    if FILTERS[filter] is None:
        out = cv2.warpPerspective(source.level0, M, size, dst=dst.reshape(dst.shape[:2]) if dst.shape[2] == 1 else dst,
                                  flags=cv2.INTER_LINEAR, borderMode=BORDERS[border], borderValue=tuple(value))
        return out.reshape(dst.shape)
    return mipwarp.warpPerspective(source.pyramid, M, size, dst=dst, flags=mipwarp.INTER_LINEAR,
                                   borderMode=BORDERS[border], borderValue=tuple(value),
                                   filter=FILTERS[filter], texels=texels)


def stored(warped: np.ndarray, source: Source, output: str) -> np.ndarray:
    """A warp's result as the file `output` stores it, in the source's dtype.

    Premultiplied colour is divided by alpha for a format that stores it
    unassociated (PNG, TIFF, Targa: _io.alpha_storage), in float64, and colour
    is 0 where alpha is 0, as OpenImageIO's unpremult and ImageMagick leave it;
    it stays premultiplied for OpenEXR, and for a format without alpha (JPEG)
    the alpha channel is dropped: colour over black. Integers are rounded half
    to even and saturated. An identity warp of an 8- or 16-bit file thus gives
    back every pixel whose alpha is above 0, bit for bit."""
    if source.alpha < 0:
        return _encoded(warped, source) if source.linear else warped
    storage = alpha_storage(output)
    colour, top = [k for k in range(warped.shape[2]) if k != source.alpha], top_of(source.dtype)
    # Premultiplied in linear light: encoded unassociated, then premultiplied
    # in codes for a format that stores it so (as from a pyramid of codes).
    divide = not source.linear and storage == UNASSOCIATED
    multiply = source.linear and storage == ASSOCIATED

    def divided(d: np.ndarray) -> None:
        a = d[..., source.alpha:source.alpha + 1]
        if divide:
            d[..., colour] = np.divide(d[..., colour] * top, a, out=np.zeros(a.shape[:2] + (len(colour),)),
                                       where=a > 0)
        elif multiply:
            d[..., colour] = d[..., colour] * a / top
    over_black = source.alpha if storage == NO_ALPHA else None
    out = _in_float64(_encoded(warped, source, over_black) if source.linear else warped, source.dtype, divided)
    return np.delete(out, source.alpha, axis=2) if storage == NO_ALPHA else out


def _encoded(warped: np.ndarray, source: Source, over_black: int | None = None) -> np.ndarray:
    """A warp of a linear pyramid encoded to the file's codes, unassociated (the alpha channel
    `over_black` taken as 1: the premultiplied colour, over black): samples/tools.cpp's encoded."""
    if over_black is not None:
        warped = warped.copy()
        warped[..., over_black] = 1
    return mipwarp.fromLinearLight(warped, source.dtype)


def alpha_dropped(source: Source, output: str) -> str:
    """", without alpha (...)" for the report where stored dropped the source's alpha, else ""."""
    return (", without alpha (the file format cannot hold it: colour over black)"
            if source.alpha >= 0 and alpha_storage(output) == NO_ALPHA else "")


def format_matrix(M: np.ndarray) -> str:
    return "\n".join("  [" + " ".join(f"{v:14.8g}" for v in row) + "]" for row in M)


def mip_levels(n: int) -> str:
    """The report's words for the levels a file holds, as the C++ twins print them."""
    return f"{n} MIP level{'' if n == 1 else 's'} in the file"


def written_format(asked: str, held: str) -> str:
    """The output's format for the report, saying so where the file format could not hold the one asked for."""
    return held if held == asked else f"{held} (the file format cannot hold {asked})"


def say(text: str) -> None:
    """Prints a line of a tool's report on stdout. A reader that left (`| head`)
    is no failure: the work is done, the rest of the report goes nowhere."""
    try:
        print(text, flush=True)
    except BrokenPipeError:
        # stdout to /dev/null, so that the interpreter's flush at exit does not fail again
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())


def print_summary(role: str, path: str, source: Source, output: str, size: tuple[int, int], held: str, detail: str,
                  M: np.ndarray, times: str) -> None:
    """What a warping tool says when done: the source (its `role`, "input" or
    "texture"), the output (`size` as (width, height), the format `held`), the
    tool's own `detail` line, the homography and the times."""
    h, w, ch = source.level0.shape
    say(f"{role:<7} {path}: {w}x{h}, {ch} channels, {source.format}, {mip_levels(source.levels)}\n"
        f"output  {output}: {size[0]}x{size[1]}, {held}\n"
        f"{detail}\n"
        f"light   {source.light}\n"
        f"homography ({role} to output pixels):\n{format_matrix(M)}\n"
        f"time    {times}")


def run_tool(prog: str, body: Callable[[], int]) -> int:
    """Runs a tool's body: a ToolError, a ValueError from mipwarp or an OSError
    becomes "prog: error: message" on one line of stderr (one line per message
    of a ToolErrors) and exit code 1."""
    try:
        return body()
    except ToolErrors as e:
        for message in e.messages:
            print(f"{prog}: error: {' '.join(message.split())}", file=sys.stderr)
    except (ToolError, ValueError, OSError) as e:
        print(f"{prog}: error: {' '.join(str(e).split())}", file=sys.stderr)
    return 1


def tool_main(prog: str, tool: Callable[[list[str] | None], int]) -> Callable[..., int]:
    """The console entry point `main(argv=None)` of a tool: `tool(argv)` under run_tool."""
    def main(argv: list[str] | None = None) -> int:
        return run_tool(prog, lambda: tool(argv))
    return main
