"""mipwarp: antialiased drop-ins for cv2.warpPerspective, cv2.warpAffine and cv2.remap.

    import mipwarp
    out = mipwarp.warpPerspective(img, H, (w, h))           # as cv2.warpPerspective
    pyr = mipwarp.Mipmap(img)                               # build once ...
    out = mipwarp.warpPerspective(pyr, H, (w, h), texels=64) # ... warp many times
    out = mipwarp.remap(img, map1, map2, mipwarp.INTER_LINEAR)  # as cv2.remap

Every output pixel is filtered over its footprint (its unit square mapped into
the source) on a MIPmap pyramid, so a homography (or remap's maps) that shrinks
the image does not alias. Arguments, constants and conventions are cv2's; the
filter's options are keyword-only arguments (filter, texels, alpha, lod).
``with mipwarp.patch_cv2(filter=...):`` points cv2.warpAffine and
cv2.warpPerspective at mipwarp's for the code the block runs (a pipeline that
calls cv2 itself).
"""

from importlib.metadata import PackageNotFoundError, version

from ._mipwarp import *  # noqa: F401,F403 - the compiled module holds the whole API

try:
    __version__ = version("mipwarp")
except PackageNotFoundError:  # imported from a build tree rather than installed
    __version__ = "unknown"

from ._patch import patch_cv2  # noqa: E402,F401 - with mipwarp.patch_cv2(): cv2's warps are mipwarp's
