"""The release wheel beside pip's cv2 (.ci/wheel-test.sh, .ci/arm.sh): both
import in the order given, agree on an identity warp, and no OpenCV library of
the system is mapped (pip's cv2 and mipwarp's wheel each carry their own
inside their extension).

Usage: python import-beside-cv2.py "cv2, mipwarp"
"""
import sys

exec(f"import {sys.argv[1]}")
import platform  # noqa: E402

import numpy as np  # noqa: E402

img = np.arange(64 * 48 * 3, dtype=np.uint8).reshape(48, 64, 3)
assert (mipwarp.warpPerspective(img, np.eye(3), (64, 48)) == cv2.warpPerspective(img, np.eye(3), (64, 48))).all()
maps = open("/proc/self/maps").read()
system = sorted({line.split()[-1] for line in maps.splitlines() if "/libopencv_" in line})
assert not system, f"system OpenCV loaded: {system}"
print(f"{platform.machine()}, import {sys.argv[1]}: cv2 {cv2.__version__} from {cv2.__file__}, "
      f"mipwarp {mipwarp.__version__} from {mipwarp.__file__}; no system OpenCV in /proc/self/maps")
