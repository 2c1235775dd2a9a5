"""Image files as numpy arrays through OpenImageIO, for the mipwarp tools.

The Python twin of the C++ bridge ``modules/mipwarp_io``: pixels keep the
file's channel order (RGB, RGBA: not cv2's BGR), a dtype that holds the file's
format without loss (uint8, uint16, float32 for half and float, float64), and
alpha is associated (premultiplied) as OpenImageIO reads it, which is what a
filter must average. Writes are atomic: a failed one leaves no file behind.
"""

from __future__ import annotations

import os

import numpy as np

import mipwarp

from . import need

oiio = need("OpenImageIO")


class ToolError(Exception):
    """A failure a tool reports on one line and exits on with a non-zero code."""


_DTYPES = {oiio.UINT8: np.uint8, oiio.UINT16: np.uint16, oiio.DOUBLE: np.float64}
_FORMATS = {np.dtype(np.uint8): "uint8", np.dtype(np.uint16): "uint16", np.dtype(np.float32): "float",
            np.dtype(np.float64): "double"}


def dtype_of(fmt: oiio.TypeDesc) -> np.dtype:
    """The numpy dtype that holds pixels of an OpenImageIO format (half and the rest become float32)."""
    return np.dtype(_DTYPES.get(fmt.basetype, np.float32))


def _one_line(message: str) -> str:
    return " ".join(message.split())


def _open(path: str) -> oiio.ImageInput:
    if not os.path.exists(path):
        raise ToolError(f"cannot read '{path}': no such file")
    if os.path.isdir(path):
        raise ToolError(f"cannot read '{path}': it is a folder")
    inp = oiio.ImageInput.open(path)
    if inp is None:
        raise ToolError(f"cannot read '{path}': {_one_line(oiio.geterror())}")
    if inp.spec().deep:
        raise ToolError(f"cannot read '{path}': deep images are not supported")
    return inp


def _read_level(inp: oiio.ImageInput, path: str, miplevel: int) -> np.ndarray:
    if not inp.seek_subimage(0, miplevel):
        raise ToolError(f"cannot read '{path}': {_one_line(inp.geterror())}")
    spec = inp.spec()
    dtype = dtype_of(spec.format)
    pixels = inp.read_image(0, miplevel, 0, spec.nchannels, _FORMATS[dtype])
    if pixels is None:
        raise ToolError(f"cannot read '{path}': {_one_line(inp.geterror())}")
    return np.ascontiguousarray(pixels.reshape(spec.height, spec.width, spec.nchannels))


def read_image(path: str) -> tuple[np.ndarray, str]:
    """Level 0 of the file's first subimage as an (h, w, c) array, and the file's format name."""
    inp = _open(path)
    try:
        return _read_level(inp, path, 0), str(inp.spec().format)
    finally:
        inp.close()


def read_levels(path: str) -> tuple[list[np.ndarray], str]:
    """Every MIP level of the file's first subimage (one for a plain image), and its format name."""
    inp = _open(path)
    try:
        fmt = str(inp.spec().format)
        levels = [_read_level(inp, path, 0)]
        while inp.seek_subimage(0, len(levels)):
            levels.append(_read_level(inp, path, len(levels)))
        return levels, fmt
    finally:
        inp.close()


def check_levels(path: str, levels: list[np.ndarray]) -> None:
    """Raises unless each level halves the one before rounding up, as mipwarp's pyramid does."""
    for k in range(1, len(levels)):
        h, w = levels[k - 1].shape[:2]
        want = ((w + 1) // 2, (h + 1) // 2)
        got = (levels[k].shape[1], levels[k].shape[0])
        if got != want:
            raise ToolError(
                f"cannot use the MIP levels of '{path}': level {k} is {got[0]}x{got[1]} where mipwarp needs "
                f"{want[0]}x{want[1]} (half of {w}x{h} rounded up); maketx rounds down for sizes that are not "
                "powers of two, so make it with 'maketx --resize', or read level 0 alone")


def read_mipmap(path: str) -> tuple[mipwarp.Mipmap, np.ndarray, int, str]:
    """The file as a pyramid: its own MIP levels (a .tx made by maketx), or
    built from level 0 where it holds one level.

    Returns the Mipmap, level 0, the number of levels the file holds, and its format name.
    """
    levels, fmt = read_levels(path)
    if len(levels) == 1:
        return mipwarp.Mipmap(levels[0]), levels[0], 1, fmt
    check_levels(path, levels)
    return mipwarp.Mipmap.fromLevels(levels), levels[0], len(levels), fmt


def check_writable(path: str) -> None:
    """Raises unless OpenImageIO has a writer for the path's extension and its folder exists and is writable."""
    out = oiio.ImageOutput.create(path)
    if out is None:
        raise ToolError(f"cannot write '{path}': {_one_line(oiio.geterror())}")
    folder = os.path.dirname(path) or "."
    if os.path.isdir(path):
        raise ToolError(f"cannot write '{path}': it is a folder")
    if not os.path.isdir(folder):
        raise ToolError(f"cannot write '{path}': folder '{folder}' does not exist")
    if not os.access(folder, os.W_OK):
        raise ToolError(f"cannot write '{path}': folder '{folder}' is not writable")


def write_image(path: str, image: np.ndarray, fmt: str | None = None) -> None:
    """Writes an (h, w) or (h, w, c) array atomically, in format `fmt` ("uint8",
    "half", ...; None keeps the array's dtype). Values convert as OpenImageIO
    converts them (uint8 written as float is scaled to [0, 1])."""
    check_writable(path)
    image = image.reshape(image.shape[0], image.shape[1], -1)
    folder, name = os.path.split(path)
    stem, ext = os.path.splitext(name)
    # Hidden, unique per process, with the same extension for writers that look at it.
    temporary = os.path.join(folder, f".{stem}.part{os.getpid()}{ext}")
    spec = oiio.ImageSpec(image.shape[1], image.shape[0], image.shape[2],
                          oiio.TypeDesc(fmt or _FORMATS[image.dtype]))
    if image.shape[2] == 2:  # grey and alpha, as OpenImageIO reads a two-channel file
        spec.channelnames = ("Y", "A")
        spec.alpha_channel = 1
    out = oiio.ImageOutput.create(path)
    try:
        ok = out.open(temporary, spec) and out.write_image(np.ascontiguousarray(image)) and out.close()
        if not ok:
            raise ToolError(f"cannot write '{path}': {_one_line(out.geterror() or oiio.geterror())}")
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.remove(temporary)
        raise
