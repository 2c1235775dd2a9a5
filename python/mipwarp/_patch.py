"""patch_cv2: cv2.warpAffine and cv2.warpPerspective pointed at mipwarp's, for the code a with block runs.

A way into a pipeline that calls cv2's warps itself (albumentations, imgaug, a
user's own code) without editing it. While any block is open, cv2's two names
hold a dispatcher; the dispatcher reads the innermost block's filter options
from a context variable, so it serves the thread (or asyncio task) that opened
the block, and every other thread gets cv2's own warp: blocks in several
threads at once, or nested, each see their own options. When the last block
closes, cv2's own functions are put back (unless someone replaced them since).
"""

from __future__ import annotations

import contextlib
import contextvars
import functools
import threading
from typing import Callable, Iterator

import mipwarp

#: The cv2 functions a block points at mipwarp's namesakes.
WARPS = ("warpAffine", "warpPerspective")

#: The filter options of the innermost open block of this thread or task, None outside every block.
_options: contextvars.ContextVar[dict | None] = contextvars.ContextVar("mipwarp_patch_cv2", default=None)

_lock = threading.Lock()  # guards the two below: the blocks open in the process, and cv2's own functions
_open = 0
_originals: dict[str, Callable] = {}


def _dispatcher(name: str, original: Callable) -> Callable:
    """cv2's `name` as a block sees it: mipwarp's with the block's options inside one, cv2's own outside."""
    @functools.wraps(original)
    def warp(*args, **kwargs):
        options = _options.get()
        if options is None:
            return original(*args, **kwargs)
        return getattr(mipwarp, name)(*args, **kwargs, **options)  # looked up per call: the module's own
    warp.mipwarp_dispatcher = True
    return warp


@contextlib.contextmanager
def patch_cv2(*, filter: int | None = None, texels: int | None = None, alpha: float | None = None,
              lod: int | None = None, linearLight: bool | None = None) -> Iterator[None]:
    """Within the block, cv2.warpAffine and cv2.warpPerspective called from this
    thread (or task) are mipwarp's, with these filter options (None: mipwarp's
    default); elsewhere they stay cv2's. Nests (the inner block's options win
    until it closes) and is safe under threads. Code that took the functions
    themselves before the block (`from cv2 import warpAffine`) keeps cv2's::

        with mipwarp.patch_cv2(filter=mipwarp.FILTER_EWA):
            augmented = pipeline(image=img)["image"]
    """
    import cv2

    global _open
    chosen = {k: v for k, v in dict(filter=filter, texels=texels, alpha=alpha, lod=lod,
                                    linearLight=linearLight).items() if v is not None}
    token = _options.set(chosen)
    with _lock:
        if _open == 0:
            for name in WARPS:
                _originals[name] = getattr(cv2, name)
                setattr(cv2, name, _dispatcher(name, _originals[name]))
        _open += 1
    try:
        yield
    finally:
        _options.reset(token)
        with _lock:
            _open -= 1
            if _open == 0:
                for name, original in _originals.items():
                    if getattr(getattr(cv2, name), "mipwarp_dispatcher", False):
                        setattr(cv2, name, original)
                _originals.clear()
