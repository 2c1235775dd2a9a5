"""The test scenes: generated textures and the homographies that warp them.

Every texture is a single-channel float32 image in [0, 1], generated here from a
fixed seed (nothing large is committed). A scene's matrix `M` maps source to
destination in OpenCV's convention (pixel centres at integers), as
cv2.warpPerspective takes it without WARP_INVERSE_MAP.
"""
from dataclasses import dataclass

import cv2
import numpy as np


@dataclass
class Scene:
    name: str
    title: str
    texture: np.ndarray  # float32, H x W, in [0, 1]
    M: np.ndarray        # 3x3 float64, source -> destination
    dsize: tuple         # (width, height)
    border: int          # cv2.BORDER_WRAP or cv2.BORDER_CONSTANT
    minifies: bool       # False for the magnification scene
    crop: tuple          # (x, y, w, h) of the destination shown in the montage


def checkerboard(size=512, square=32):
    i = np.arange(size) // square
    return ((i[:, None] + i[None, :]) % 2).astype(np.float32)


def text_page(width, height, scale=0.55, thickness=1, seed=1):
    """Black text on white, antialiased, like a printed page."""
    rng = np.random.default_rng(seed)
    words = ("mipmap gaussian filter footprint texel level detail anisotropic quad pixel "
             "homography warp perspective aliasing sampling horizon plane edge function").split()
    # Render at 4x and reduce by area, so that the glyphs are properly antialiased.
    big = np.full((height * 4, width * 4), 255, np.uint8)
    line = int(26 * scale * 4)
    y = line
    while y < big.shape[0] - line // 3:
        text = " ".join(rng.choice(words, 12))
        cv2.putText(big, text, (int(8 * scale * 4), y), cv2.FONT_HERSHEY_SIMPLEX, scale * 4, 0,
                    thickness * 4, cv2.LINE_AA)
        y += line
    return cv2.resize(big, (width, height), interpolation=cv2.INTER_AREA).astype(np.float32) / 255


def natural(size=512, seed=2):
    """A periodic 1/f-noise texture with some oriented structure (grass, stone)."""
    rng = np.random.default_rng(seed)
    f = np.fft.fftfreq(size)
    fx, fy = np.meshgrid(f, f)
    r = np.hypot(fx, fy)
    r[0, 0] = 1
    spectrum = (rng.normal(size=(size, size)) + 1j * rng.normal(size=(size, size))) / r ** 1.1
    # A band of stronger, oriented detail: a grain the eye reads as texture.
    spectrum *= 1 + 3 * np.exp(-((fx * 0.8 + fy * 0.6) ** 2) / 0.002) * (r > 0.05)
    spectrum[0, 0] = 0
    img = np.real(np.fft.ifft2(spectrum))
    img = (img - img.mean()) / (4 * img.std()) + 0.5
    return np.clip(img, 0, 1).astype(np.float32)


def ground_plane(dsize, texture_size, horizon=-16.0, near_scale=1.0, angle_deg=20.0, origin=(0.0, 0.0)):
    """Source -> destination homography of an infinite textured ground plane.

    Destination row y sees the plane at depth proportional to 1 / (y - horizon);
    the horizon lies above the top row so that every footprint is bounded, yet
    the top rows are read with long thin footprints. At the bottom row one
    destination pixel spans about `near_scale` texels. The plane is turned by
    `angle_deg` so that no texture axis lines up with the screen.
    """
    w, h = dsize
    depth_bottom = h - 1 - horizon
    s = near_scale * depth_bottom            # du/dx = s / (y - horizon)
    s2 = near_scale * depth_bottom ** 2      # dv/dy = s2 / (y - horizon)^2
    cx = (w - 1) / 2
    # Destination -> plane: (x, y) -> (s (x - cx), s2) / (y - horizon).
    to_plane = np.array([[s, 0, -s * cx], [0, 0, s2], [0, 1, -horizon]], np.float64)
    a = np.deg2rad(angle_deg)
    rot = np.array([[np.cos(a), -np.sin(a), origin[0]], [np.sin(a), np.cos(a), origin[1]], [0, 0, 1]])
    to_source = rot @ to_plane
    return np.linalg.inv(to_source)


def document_photo(seed=3):
    """A page photographed at an angle: the page, rendered large, warped into a
    1600x1200 photo with a grey background, the top-right corner of the page
    slightly outside the frame. Returns the photo and the page's corners in it."""
    page = text_page(1200, 1600, scale=1.1, thickness=2, seed=seed)
    corners = np.array([[260, 80], [1640, 150], [1480, 1180], [180, 1120]], np.float64)
    page_corners = np.array([[0, 0], [1199, 0], [1199, 1599], [0, 1599]], np.float64)
    H = cv2.getPerspectiveTransform(page_corners.astype(np.float32), corners.astype(np.float32))
    # Supersample the photo 2x and reduce by area so that the photo itself is not aliased.
    H2 = np.diag([2.0, 2.0, 1.0]) @ H @ np.diag([0.5, 0.5, 1.0])
    big = cv2.warpPerspective(page * 0.85 + 0.1, H2, (3200, 2400), flags=cv2.INTER_AREA,
                              borderMode=cv2.BORDER_CONSTANT, borderValue=0.3)
    photo = cv2.resize(big, (1600, 1200), interpolation=cv2.INTER_AREA)
    return np.clip(photo, 0, 1).astype(np.float32), corners


def about_centre(dst_centre, src_centre, angle_deg, scale):
    """Source -> destination: rotate by angle and scale about src_centre, which lands on dst_centre."""
    A = cv2.getRotationMatrix2D(tuple(map(float, src_centre)), angle_deg, scale)
    A[:, 2] += np.asarray(dst_centre) - np.asarray(src_centre)
    return np.vstack([A, [0, 0, 1]])


def make_scenes():
    plane_dsize = (512, 384)
    plane = ground_plane(plane_dsize, 512)
    scenes = [
        Scene("checker_plane", "checkerboard plane", checkerboard(), plane, plane_dsize, cv2.BORDER_WRAP, True,
              (176, 0, 160, 120)),
        Scene("text_plane", "text plane", text_page(512, 512), plane, plane_dsize, cv2.BORDER_WRAP, True,
              (176, 40, 160, 120)),
        Scene("natural_plane", "natural plane", natural(), plane, plane_dsize, cv2.BORDER_WRAP, True,
              (176, 0, 160, 120)),
    ]
    photo, corners = document_photo()
    page_size = (300, 400)  # the rectified page: 4-5x smaller than in the photo
    dst_corners = np.array([[0, 0], [page_size[0] - 1, 0], [page_size[0] - 1, page_size[1] - 1],
                            [0, page_size[1] - 1]], np.float32)
    rectify = cv2.getPerspectiveTransform(corners.astype(np.float32), dst_corners).astype(np.float64)
    scenes.append(Scene("document", "document rectified", photo, rectify, page_size, cv2.BORDER_CONSTANT, True,
                        (150, 0, 150, 110)))

    mixed = np.clip(0.6 * natural(1024, seed=4) + 0.4 * text_page(1024, 1024, scale=0.7, seed=5), 0, 1)
    mixed = mixed[:768].astype(np.float32)
    # Destination pixel x covers source pixels 4x .. 4x + 3, centred at 4x + 1.5: cv2.resize's INTER_AREA.
    shrink = np.array([[0.25, 0, -0.375], [0, 0.25, -0.375], [0, 0, 1]])
    scenes.append(Scene("shrink4", "4x shrink", mixed, shrink, (256, 192), cv2.BORDER_CONSTANT, True,
                        (64, 48, 128, 96)))
    scenes.append(Scene("rotate3", "rotation, 3x shrink", mixed,
                        about_centre((191.5, 127.5), (511.5, 383.5), 30.0, 1 / 3), (384, 256),
                        cv2.BORDER_CONSTANT, True, (128, 64, 128, 96)))
    scenes.append(Scene("magnify", "2.5x magnification", mixed,
                        about_centre((199.5, 149.5), (400.5, 300.5), 0.0, 2.5), (400, 300),
                        cv2.BORDER_CONSTANT, False, (136, 102, 128, 96)))
    return scenes
