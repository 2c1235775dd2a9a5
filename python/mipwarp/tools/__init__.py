"""mipwarp's command-line tools: mipwarp-rectify, mipwarp-plane, mipwarp-batch.

They need packages that mipwarp itself does not: ``pip install 'mipwarp[tools]'``
(and ``'mipwarp[dask]'`` for ``mipwarp-batch --scheduler``). A tool started
without one says so on one line and exits with code 1.
"""

from __future__ import annotations

import importlib
from types import ModuleType

#: The pip package and the extra that provide each module the tools import beyond numpy and mipwarp.
OPTIONAL = {"cv2": ("opencv-python-headless", "tools"), "OpenImageIO": ("OpenImageIO", "tools"),
            "tqdm": ("tqdm", "tools"), "distributed": ("distributed", "dask")}


class MissingDependency(SystemExit):
    """An OPTIONAL module is not installed: the tool exits with one line naming the extra."""

    def __init__(self, package: str, extra: str):
        super().__init__(f"mipwarp: error: this tool needs the Python package {package}, which is not installed: "
                         f"pip install 'mipwarp[{extra}]'")
        self.package = package


def need(module: str) -> ModuleType:
    """Imports one of the OPTIONAL modules, or raises MissingDependency."""
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as e:
        if e.name != module:  # the module is there but broken: its own error says more
            raise
        raise MissingDependency(*OPTIONAL[module]) from None
