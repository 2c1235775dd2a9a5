"""mipwarp-rectify: a photo of a planar object (a page, a sign, a facade) and
its four corners in, a fronto-parallel image of it out. The twin of the C++
``mipwarp_rectify``: same arguments, same homography, same pixels."""

from __future__ import annotations

import json
import os
import sys
import time


from . import _common as c
from ._io import ToolError, write_image


def corners_from_json(path: str) -> str:
    """The corner list of a file {"corners": [[x0, y0], [x1, y1], [x2, y2], [x3, y3]]}."""
    try:
        with open(path) as f:
            points = json.load(f)["corners"]
        return ",".join(repr(float(v)) for point in points for v in point)
    except (OSError, ValueError, KeyError, TypeError):
        raise ToolError(f"the corner file '{path}' needs {{\"corners\": [[x0, y0], [x1, y1], [x2, y2], [x3, y3]]}}") \
            from None


def parser() -> c.Parser:
    p = c.Parser(prog="mipwarp-rectify",
                 description="A fronto-parallel image of a planar object in a photo, filtered by mipwarp.",
                 example="photo.jpg page.png --corners 300,120,820,190,900,860,180,820 --size 850x1100")
    c.add_image_arguments(p, "input", "the photo")
    p.add_argument("--corners", required=True, metavar="CORNERS",
                   help="the object's corners clockwise from top-left, in pixel coordinates of INPUT: "
                        "x0,y0,x1,y1,x2,y2,x3,y3, or a JSON file {\"corners\": [[x0, y0], ...]}")
    p.add_argument("--size", metavar="WxH",
                   help="output size (default: the page's shape, its aspect ratio from the corners as a camera "
                        "sees them, no edge shrunk; one side 0 keeps that aspect ratio)")
    c.add_filter(p)
    c.add_border(p, "INPUT")
    c.add_common_tail(p, "INPUT")
    c.add_overwrite(p, "INPUT")
    return p


def rectify(argv: list[str] | None) -> int:
    a = parser().parse_args(argv)
    corners = c.parse_corners(corners_from_json(a.corners) if os.path.isfile(a.corners) else a.corners)
    requested = c.parse_size(a.size) if a.size else (0, 0)
    value = c.border_value(a.border_value)
    c.prepare_output(a.output, a.input, a.overwrite)

    start = time.perf_counter()
    source = c.read_source(a.input, a.max_pixels, a.linear_light)
    read = time.perf_counter()
    size = c.rectified_size(corners, (source.level0.shape[1], source.level0.shape[0]), requested)
    M = c.rectify_homography(corners, size)
    result = c.stored(c.warp(source, M, size, a.filter, a.texels, a.border, value), source, a.output)
    warped = time.perf_counter()
    out_fmt = c.DEPTHS[a.depth] or source.format
    held = c.written_format(out_fmt, write_image(a.output, result, out_fmt)) + c.alpha_dropped(source, a.output)
    written = time.perf_counter()

    c.print_summary("input", a.input, source, a.output, size, held,
                    f"filter  {a.filter} (texels {a.texels})", M,
                    f"read and pyramid {1e3 * (read - start):.1f} ms, warp {1e3 * (warped - read):.1f} ms, "
                    f"write {1e3 * (written - warped):.1f} ms")
    return 0


main = c.tool_main("mipwarp-rectify", rectify)


if __name__ == "__main__":
    sys.exit(main())
