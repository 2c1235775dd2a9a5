"""Image files as numpy arrays through OpenImageIO, for the mipwarp tools.

The Python twin of the C++ bridge ``modules/mipwarp_io``: pixels keep the
file's channel order (RGB, RGBA: not cv2's BGR), a dtype that holds the file's
format without loss (uint8, uint16, float32 for half and float, float64), and
the values as the file stores them, both ways: alpha that a PNG keeps
unassociated is read and written unassociated, not premultiplied in 8 bits by
OpenImageIO (which loses colour where alpha is small); the tools premultiply
in float themselves (_common.read_source).

An input that decodes with an error, or with a decoder's warning of missing
data (a truncated JPEG decodes to grey rows and a warning), fails with the
decoder's words: no output is made from part of a file, and the decoder's own
stray lines on stderr (libpng's) are not printed. An image whose header claims
more than a limit of pixels (MAX_PIXELS; --max-pixels) is refused before any
pixel is decoded, as Pillow refuses a decompression bomb. Writes are atomic and
durable: the file is encoded into memory (a memfd), its bytes copied to a hidden
temporary beside the output, flushed to disk, then renamed, so an output that exists is complete; a failed write
leaves nothing, and the temporaries a killed run left are removed by a later
one (remove_stale_temporaries).
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import stat
import sys
import tempfile
import threading
from typing import Iterator, NamedTuple

import numpy as np

import mipwarp

from . import need

oiio = need("OpenImageIO")


class ToolError(Exception):
    """A failure a tool reports on one line and exits on with a non-zero code."""


class ToolErrors(ToolError):
    """Several failures found in one pass of checks, each reported on a line of its own."""

    def __init__(self, messages: list[str]):
        super().__init__("; ".join(messages))
        self.messages = messages


#: The default limit on the pixels of an image the tools read: 16384 x 16384 (2^28), the largest source they are
#: measured on, as Pillow's MAX_IMAGE_PIXELS guards its decoder (theirs: 2^30 / 12, about 9459 x 9459); as
#: modules/mipwarp_io's kMaxPixels.
MAX_PIXELS = 1 << 28

_DTYPES = {oiio.UINT8: np.uint8, oiio.UINT16: np.uint16, oiio.DOUBLE: np.float64}
_FORMATS = {np.dtype(np.uint8): "uint8", np.dtype(np.uint16): "uint16", np.dtype(np.float32): "float",
            np.dtype(np.float64): "double"}


def dtype_of(fmt: oiio.TypeDesc) -> np.dtype:
    """The numpy dtype that holds pixels of an OpenImageIO format (half and the rest become float32)."""
    return np.dtype(_DTYPES.get(fmt.basetype, np.float32))


class ImageAlpha(NamedTuple):
    """Where a file's alpha channel is, and whether the file keeps colour apart from it."""
    channel: int = -1           # -1: no alpha
    unassociated: bool = False  # colour stored unassociated (PNG, Targa, TIFF marked so), not premultiplied


def _one_line(message: str) -> str:
    return " ".join(message.split())


_DECODING = threading.RLock()


@contextlib.contextmanager
def _decoder_stderr() -> Iterator[None]:
    """While a file is decoded, stderr (fd 2) goes to a temporary file;
    afterwards libpng's own lines are dropped and anything else is written
    back. libpng hands an error to OpenImageIO's handler, which returns, so
    libpng's default handler prints it too ("libpng error: IDAT: CRC error"): a
    stray line beside the tool's message, which carries the same words. One
    decode at a time per process: fd 2 is the process's (as modules/mipwarp_io)."""
    with _DECODING, tempfile.TemporaryFile() as captured:
        sys.stderr.flush()
        saved = os.dup(2)
        os.dup2(captured.fileno(), 2)
        try:
            yield
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            captured.seek(0)
            kept = b"".join(line for line in captured if not line.startswith(b"libpng error: "))
            if kept:
                os.write(2, kept)


def _open(path: str, max_pixels: int = 0) -> oiio.ImageInput:
    """The file opened, its header read: refused where it claims more than `max_pixels` pixels (0: no limit)."""
    if not os.path.exists(path):
        raise ToolError(f"cannot read '{path}': no such file")
    info = os.stat(path)
    if stat.S_ISDIR(info.st_mode):
        raise ToolError(f"cannot read '{path}': it is a folder")
    if stat.S_ISREG(info.st_mode) and info.st_size == 0:
        raise ToolError(f"cannot read '{path}': the file is empty (0 bytes)")
    config = oiio.ImageSpec()  # unassociated colour as the file stores it (PNG's), not premultiplied in its bits
    config.attribute("oiio:UnassociatedAlpha", 1)
    inp = oiio.ImageInput.open(path, config)
    if inp is None:
        raise ToolError(f"cannot read '{path}': {_one_line(oiio.geterror())}")
    spec = inp.spec()
    if spec.deep:
        raise ToolError(f"cannot read '{path}': deep images are not supported")
    pixels = spec.width * spec.height * max(1, spec.depth)
    if 0 < max_pixels < pixels:
        inp.close()
        raise ToolError(f"cannot read '{path}': its header says {spec.width}x{spec.height}, {pixels} pixels, over "
                        f"the limit of {max_pixels} that guards against decompression bombs: give --max-pixels to "
                        "raise it")
    return inp


def _read_level(inp: oiio.ImageInput, path: str, miplevel: int) -> np.ndarray:
    if not inp.seek_subimage(0, miplevel):
        raise ToolError(f"cannot read '{path}': {_one_line(inp.geterror())}")
    spec = inp.spec()
    dtype = dtype_of(spec.format)
    pixels = inp.read_image(0, miplevel, 0, spec.nchannels, _FORMATS[dtype])
    # has_error too: a decoder's warning (libjpeg's "Premature end of JPEG
    # file") comes with pixels, made up where the file ends.
    if pixels is None or inp.has_error:
        raise ToolError(f"cannot read '{path}': {_one_line(inp.geterror())}")
    return np.ascontiguousarray(pixels.reshape(spec.height, spec.width, spec.nchannels))


def _alpha(spec: oiio.ImageSpec) -> ImageAlpha:
    return ImageAlpha(spec.alpha_channel,
                      spec.alpha_channel >= 0 and spec.get_int_attribute("oiio:UnassociatedAlpha", 0) != 0)


def read_image(path: str, max_pixels: int = MAX_PIXELS) -> tuple[np.ndarray, str]:
    """Level 0 of the file's first subimage as an (h, w, c) array, as stored, and the file's format name;
    a file of more than `max_pixels` pixels (0: no limit) is refused from its header."""
    with _decoder_stderr():
        inp = _open(path, max_pixels)
        try:
            return _read_level(inp, path, 0), str(inp.spec().format)
        finally:
            inp.close()


def read_levels(path: str, max_pixels: int = MAX_PIXELS) -> tuple[list[np.ndarray], str, ImageAlpha]:
    """Every MIP level of the file's first subimage (one for a plain image), as
    read_image reads level 0, its format name and its alpha."""
    with _decoder_stderr():
        inp = _open(path, max_pixels)
        try:
            fmt, alpha = str(inp.spec().format), _alpha(inp.spec())
            levels = [_read_level(inp, path, 0)]
            while inp.seek_subimage(0, len(levels)):
                levels.append(_read_level(inp, path, len(levels)))
            return levels, fmt, alpha
        finally:
            inp.close()


def color_space(path: str) -> str:
    """The colour space the file's metadata names (OpenImageIO's "oiio:ColorSpace": "sRGB",
    "srgb_rec709_scene", "Linear", ...), "" where it names none."""
    with _decoder_stderr():
        inp = _open(path)
        try:
            return inp.spec().get_string_attribute("oiio:ColorSpace")
        finally:
            inp.close()


def pyramid_of(levels: list[np.ndarray], path: str) -> mipwarp.Mipmap:
    """A pyramid of a file's levels: built from level 0 where there is one,
    else the levels as they are, each of which must halve the one before
    rounding up, as mipwarp's pyramid does (`path` names the file in the error)."""
    if len(levels) == 1:
        return mipwarp.Mipmap(levels[0])
    for k in range(1, len(levels)):
        h, w = levels[k - 1].shape[:2]
        want = ((w + 1) // 2, (h + 1) // 2)
        got = (levels[k].shape[1], levels[k].shape[0])
        if got != want:
            raise ToolError(
                f"cannot use the MIP levels of '{path}': level {k} is {got[0]}x{got[1]} where mipwarp needs "
                f"{want[0]}x{want[1]} (half of {w}x{h} rounded up); maketx rounds down for sizes that are not "
                "powers of two, so make it with 'maketx --resize', or read level 0 alone")
    return mipwarp.Mipmap.fromLevels(levels)


#: How a file format keeps alpha (alpha_storage), as modules/mipwarp_io's AlphaStorage.
NO_ALPHA, ASSOCIATED, UNASSOCIATED = "none", "associated", "unassociated"


def alpha_storage(path: str) -> str:
    """How the format of `path` keeps alpha: UNASSOCIATED where the file stores
    colour apart from alpha and OpenImageIO's writer stores it as given when
    told so (PNG, TIFF, Targa): hand write_image unassociated colour; NO_ALPHA
    where the writer has no alpha (JPEG): hand it colour alone; ASSOCIATED
    otherwise (OpenEXR; OpenImageIO converts for the formats it knows to store
    colour unassociated): hand it premultiplied. write_image writes the pixels as they are."""
    out = oiio.ImageOutput.create(path)
    if out is not None and out.format_name() in ("png", "tiff", "targa"):
        return UNASSOCIATED
    return NO_ALPHA if out is not None and not out.supports("alpha") else ASSOCIATED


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


_TEMPORARY = re.compile(r"\.(?P<stem>.+)\.part(?P<pid>[0-9]+)(?P<ext>\.[^.]*)?")


def temporary_path(path: str, pid: int | None = None) -> str:
    """Where write_image puts the pixels of `path` before the rename:
    ".STEM.partPID.EXT" beside it, hidden, unique per process, with the
    output's extension for writers that look at it (as modules/mipwarp_io)."""
    folder, name = os.path.split(path)
    stem, ext = os.path.splitext(name)
    return os.path.join(folder, f".{stem}.part{os.getpid() if pid is None else pid}{ext}")


def _running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # someone else's process
        return True
    return True


def remove_stale_temporaries(outputs: list[str]) -> list[str]:
    """Removes the temporaries of these outputs (temporary_path's pattern, no
    other file) whose writing process no longer runs on this machine: what a
    killed run left. Returns the paths removed."""
    wanted: dict[str, set[tuple[str, str]]] = {}
    for path in outputs:
        folder, name = os.path.split(path)
        wanted.setdefault(folder or ".", set()).add(os.path.splitext(name))
    removed = []
    for folder, names in wanted.items():
        try:
            entries = os.listdir(folder)
        except OSError:  # no folder: nothing was left there
            continue
        for entry in entries:
            m = _TEMPORARY.fullmatch(entry)
            if m and (m["stem"], m["ext"] or "") in names and not _running(int(m["pid"])):
                _remove(os.path.join(folder, entry))  # another run may have removed it first
                if not os.path.lexists(os.path.join(folder, entry)):
                    removed.append(os.path.join(folder, entry))
    return removed


def _flush_to_disk(path: str) -> None:
    """fsync: the file's bytes (or a folder's entries) are on the disk, not only in the page cache."""
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def write_image(path: str, image: np.ndarray, fmt: str | None = None) -> str:
    """Writes an (h, w) or (h, w, c) array atomically, in format `fmt` ("uint8",
    "half", ...; None keeps the array's dtype), and returns the format the file
    holds: the file format's nearest where it has not `fmt` (JPEG stores uint8).
    Values convert as OpenImageIO converts them (uint8 written as float is
    scaled to [0, 1]).

    The temporary is flushed to disk before the rename, and the folder after
    it, so that a crash of the machine cannot leave a renamed but empty file."""
    check_writable(path)
    image = image.reshape(image.shape[0], image.shape[1], -1)
    temporary = temporary_path(path)
    spec = oiio.ImageSpec(image.shape[1], image.shape[0], image.shape[2],
                          oiio.TypeDesc(fmt or _FORMATS[image.dtype]))
    if image.shape[2] == 2:  # grey and alpha, as OpenImageIO reads a two-channel file
        spec.channelnames = ("Y", "A")
        spec.alpha_channel = 1
    if alpha_storage(path) == UNASSOCIATED:
        spec.attribute("oiio:UnassociatedAlpha", 1)  # stored as given
    out = oiio.ImageOutput.create(path)
    try:
        with _encoding_into(out, temporary) as encoded:
            ok = out.open(encoded, spec) and out.write_image(np.ascontiguousarray(image)) and out.close()
            if not ok:
                why = _one_line(out.geterror() or oiio.geterror())
                out.close()  # a failed write leaves the file open
                raise ToolError(f"cannot write '{path}': {why}")
        held = _check_reads_back(temporary, path, image.shape)
        _flush_to_disk(temporary)  # ENOSPC may first show here, where the file system allocates late
        os.replace(temporary, path)
    except OSError as e:
        _remove(temporary)
        raise ToolError(f"cannot write '{path}': {e.strerror}") from None
    except BaseException:
        _remove(temporary)
        raise
    try:  # the rename's own durability, at best: the file is complete either way
        _flush_to_disk(os.path.dirname(path) or ".")
    except OSError:
        pass
    return held


#: Writers that choose their codec by the file name's extension (JPEG 2000's .j2k or .jp2: to a /proc path it
#: writes nothing): they write the temporary itself, which has it, and report a full disk as they do
#: (modules/mipwarp_io).
_NAMED_WRITERS = {"jpeg2000"}


@contextlib.contextmanager
def _encoding_into(out: oiio.ImageOutput, temporary: str) -> Iterator[str]:
    """The path the encoder `out` is to write; its bytes are in `temporary` when the block ends. A file in
    memory (a memfd, by its /proc path), so that no encoder sees a full disk (libjpeg ends the process on a
    failed write, through its error_exit; OpenImageIO's WebP writer retries a failed write without end) and
    the copy to the disk fails in errno's words; `temporary` itself for _NAMED_WRITERS."""
    if out.format_name() in _NAMED_WRITERS:
        yield temporary
        return
    with open(os.memfd_create("mipwarp-encoded", os.MFD_CLOEXEC), "w+b") as memory:
        yield f"/proc/self/fd/{memory.fileno()}"
        with open(temporary, "wb") as disk:
            shutil.copyfileobj(memory, disk)


def _check_reads_back(temporary: str, path: str, shape: tuple) -> str:
    """The pixel format the file just written holds; raises unless it decodes whole, to the shape written.
    Writers do not all report a failed write (OpenImageIO's PNG writer closes
    without an error after the disk filled): the last check of what the disk holds."""
    try:
        back, held = read_image(temporary, 0)
        if back.shape != shape:
            raise ToolError(f"it reads back as {back.shape[1]}x{back.shape[0]}x{back.shape[2]}")
    except ToolError as e:
        why = str(e).replace(f"cannot read '{temporary}': ", "")
        raise ToolError(f"cannot write '{path}': the file written does not read back whole: {why}") from None
    return held


def _remove(path: str) -> None:
    """Removes a temporary, at best: where it cannot (a folder made read-only
    meanwhile), a later run's remove_stale_temporaries does."""
    try:
        os.remove(path)
    except OSError:
        pass
