"""mipwarp-plane: a texture tiled on an infinite ground plane, seen from a
camera above it - the horizon test of the paper's Figure 5, where every level
of detail appears in one picture and aliasing shows near the horizon. The twin
of the C++ ``mipwarp_plane``; :func:`groundPlaneHomography` is its camera."""

from __future__ import annotations

import math
import sys
import time

import numpy as np

from . import _common as c
from . import need
from ._io import ToolError, write_image

cv2 = need("cv2")


def groundPlaneHomography(texture: tuple[int, int], output: tuple[int, int], height: float = 0.25,
                          pitch: float = 20.0, yaw: float = 30.0, fov: float = 60.0) -> np.ndarray:
    """The 3x3 homography from texture pixels to output pixels for a texture
    tiled on the ground plane z = 0, seen by a pinhole camera.

    texture, output: sizes as (width, height), like cv2's dsize.
    height: of the camera above the plane, in texture widths (one tile is 1 x aspect).
    pitch: degrees the optical axis looks below the horizon, in (0, 90].
    yaw: degrees the camera turns right about the vertical.
    fov: horizontal field of view in degrees, in (0, 180).

    Texture pixels are squares 1 / texture width wide on the ground, with rows
    running away from the camera when yaw is 0 (the texture reads upright), and
    the texture's centre lies where the optical axis meets the ground, so it is
    at the image centre: the warp takes the source's centre to be in front of
    the camera when the horizon crosses the image. The focal length is
    (output width / 2) / tan(fov / 2), the principal point the image centre.
    Ground straight ahead at horizontal distance d from the camera lands on row
    cy + f tan(atan(height / d) - pitch): the horizon is row cy - f tan(pitch).
    Points above it have w < 0 (behind the camera). Pass the result to
    warpPerspective with BORDER_WRAP to tile the plane.
    """
    if not (height > 0 and math.isfinite(height)):
        raise ToolError("the camera height must be positive")
    if not 0 < pitch <= 90:
        raise ToolError("the pitch must be in (0, 90] degrees: the camera looks down")
    if not 0 < fov < 180:
        raise ToolError("the field of view must be in (0, 180) degrees")
    if not abs(yaw) <= 360:
        raise ToolError("the yaw must be in [-360, 360] degrees")
    p, y = math.radians(pitch), math.radians(yaw)
    f = output[0] * 0.5 / math.tan(math.radians(fov) * 0.5)
    K = np.array([[f, 0, (output[0] - 1) * 0.5], [0, f, (output[1] - 1) * 0.5], [0, 0, 1]])
    # Rows: the camera's right, down and forward axes in ground coordinates
    # (x east, y north, z up); forward is pitched down, then yawed to the right.
    R = np.array([[math.cos(y), -math.sin(y), 0],
                  [-math.sin(p) * math.sin(y), -math.sin(p) * math.cos(y), -math.cos(p)],
                  [math.cos(p) * math.sin(y), math.cos(p) * math.cos(y), -math.sin(p)]])
    # Texture pixel (u, v, 1) to the ground point minus the camera centre.
    s, ahead = 1.0 / texture[0], height / math.tan(p)
    centre_u, centre_v = (texture[0] - 1) * 0.5, (texture[1] - 1) * 0.5
    G = np.array([[s, 0, -centre_u * s + ahead * math.sin(y)],
                  [0, -s, centre_v * s + ahead * math.cos(y)],
                  [0, 0, -height]])
    return K @ R @ G


def label(panel: np.ndarray, text: str, white: float, alpha: int) -> None:
    """The filter's name in the panel's top-left corner, light on a dark shadow;
    alpha (channel `alpha`, if any) is opaque under the text. `white` is the
    source's largest value. Each is drawn as a coverage mask on 8 bits (cv2 5
    draws text on 8-bit images only) and composited over the panel: panel
    (1 - k) + colour k, which on a premultiplied panel is the text over the
    image (as the C++ tool draws it)."""
    scale = max(0.5, panel.shape[0] / 400.0)
    thickness = max(1, int(math.floor(scale * 2 + 0.5)))
    at = (int(10 * scale), int(30 * scale))
    shadow = [0.0] * panel.shape[2]
    if 0 <= alpha < len(shadow):
        shadow[alpha] = white
    for colour, width in ((shadow, thickness + 3), ([white] * panel.shape[2], thickness)):
        cover = np.zeros(panel.shape[:2], np.uint8)
        cv2.putText(cover, text, at, cv2.FONT_HERSHEY_SIMPLEX, scale, 255, width, cv2.LINE_AA)
        k = cover[..., None] / 255.0
        p = panel * (1 - k) + np.array(colour) * k
        panel[...] = np.clip(np.rint(p), 0, white) if np.issubdtype(panel.dtype, np.integer) else p


def parser() -> c.Parser:
    p = c.Parser(prog="mipwarp-plane",
                 description="A texture tiled on an infinite ground plane, filtered by mipwarp.",
                 example="texture.png plane.png --size 480x300 --height 0.2 --pitch 12 --yaw 25 --filter all")
    c.add_image_arguments(p, "texture", "the texture")
    p.add_argument("--size", default="640x400", metavar="WxH", help="output size of each view; default %(default)s")
    p.add_argument("--height", type=float, default=0.25, metavar="H",
                   help="camera height above the plane, in texture widths; default %(default)s")
    p.add_argument("--pitch", type=float, default=20.0, metavar="DEG",
                   help="degrees the camera looks below the horizon; default %(default)s")
    p.add_argument("--yaw", type=float, default=30.0, metavar="DEG",
                   help="degrees the camera turns right; default %(default)s")
    p.add_argument("--fov", type=float, default=60.0, metavar="DEG",
                   help="horizontal field of view in degrees; default %(default)s")
    c.add_filter(p, montage=True)
    c.add_common_tail(p, "TEXTURE")
    c.add_overwrite(p, "TEXTURE")
    return p


def plane(argv: list[str] | None) -> int:
    a = parser().parse_args(argv)
    size = c.parse_size(a.size)
    if 0 in size:
        raise ToolError("--size needs both sides, e.g. 640x400")
    chosen = list(c.FILTERS) if a.filter == "all" else [a.filter]
    c.prepare_output(a.output, a.texture, a.overwrite)

    source = c.read_source(a.texture, a.max_pixels, a.linear_light)
    th, tw, ch = source.level0.shape
    M = groundPlaneHomography((tw, th), size, a.height, a.pitch, a.yaw, a.fov)
    result = np.empty((size[1], size[0] * len(chosen), ch), source.level0.dtype)
    times = []
    for i, name in enumerate(chosen):
        start = time.perf_counter()
        panel = result[:, i * size[0]:(i + 1) * size[0]]
        panel[...] = c.warp(source, M, size, name, a.texels, "wrap")
        times.append(f"{name} {1e3 * (time.perf_counter() - start):.1f} ms")
        if len(chosen) > 1:
            label(panel, name, c.pyramid_top(source), source.alpha)
    out_fmt = c.DEPTHS[a.depth] or source.format
    held = (c.written_format(out_fmt, write_image(a.output, c.stored(result, source, a.output), out_fmt))
            + c.alpha_dropped(source, a.output))

    c.print_summary("texture", a.texture, source, a.output, (result.shape[1], result.shape[0]), held,
                    f"camera  height {a.height:g}, pitch {a.pitch:g}, yaw {a.yaw:g}, fov {a.fov:g}", M,
                    ", ".join(times))
    return 0


main = c.tool_main("mipwarp-plane", plane)


if __name__ == "__main__":
    sys.exit(main())
