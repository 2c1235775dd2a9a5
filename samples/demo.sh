#!/usr/bin/env bash
# The sample tools' main job: make a page photographed at an angle and a
# checker-and-text texture (generated, nothing downloaded), rectify the page,
# render the texture on a ground plane with every filter, and write it all to
# out/ (replacing what an earlier run wrote there: --overwrite). Installs what
# it needs first (idempotently), then uses the tools in $BUILD_DIR (default
# build/), building them if needed.
#
#   samples/demo.sh            # C++ tools
#   samples/demo.sh --python   # the Python twins (installs the package first)
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/.ci/install-deps.sh"
build=${BUILD_DIR:-$root/build}
out=${OUT_DIR:-$root/out}
if [ "${1:-}" = "--python" ]; then
  python3 -m pip install --root-user-action=ignore --disable-pip-version-check -q "$root"
  rectify=(mipwarp-rectify) plane=(mipwarp-plane)
else
  if [ ! -x "$build/samples/mipwarp_rectify" ] || [ ! -x "$build/samples/mipwarp_plane" ]; then
    cmake -S "$root" -B "$build" -G Ninja -DMIPWARP_BUILD_SAMPLES=ON
    cmake --build "$build" -j2 --target mipwarp_rectify mipwarp_plane
  fi
  rectify=("$build/samples/mipwarp_rectify") plane=("$build/samples/mipwarp_plane")
fi
mkdir -p "$out"
font=(-font DejaVu-Sans)
convert -list font | grep -q "Font: DejaVu-Sans$" || font=() # ImageMagick's default font otherwise

# A letter-sized page at 100 dpi: a title, a paragraph and a ruled grid whose
# fine lines alias when the page is shrunk without filtering.
grid=""
for i in $(seq 0 35); do grid+="line $((70 + i * 20)),500 $((70 + i * 20)),1020 "; done
for j in $(seq 0 26); do grid+="line 70,$((500 + j * 20)) 770,$((500 + j * 20)) "; done
convert -size 850x1100 xc:white "${font[@]}" -fill '#202020' \
  -pointsize 60 -annotate +70+140 "Footprint filtering" \
  -pointsize 24 -interline-spacing 10 -annotate +70+230 \
  "$(printf '%s\n' "Each output pixel is its unit square mapped into" \
    "the source: a quad. mipwarp reads the MIPmap level" \
    "that holds about M texels under it and weights them" \
    "by a Gaussian of the distance to the projected centre.")" \
  -fill none -stroke "#3050a0" -strokewidth 2 -draw "$grid" PNG24:"$out/page.png"

# The page photographed at an angle on a desk, by a pinhole camera of square
# pixels with its principal point at the photo's centre (focal length 1228 px,
# the page 1713 units away, tilted 30 degrees back), as mipwarp_rectify assumes
# when it recovers the page's shape from its corners. ImageMagick puts pixel
# centres at +0.5, so its page corners (0,0) ... (850,1100) are, in OpenCV's
# pixel coordinates of the photo, the targets below minus 0.5.
corners_im=(299,122 816,186 901,866 182,815)
distort=""
page_corners=(0,0 850,0 850,1100 0,1100)
for i in 0 1 2 3; do distort+="${page_corners[$i]} ${corners_im[$i]}  "; done
convert "$out/page.png" -background '#6b6359' -virtual-pixel background \
  -define distort:viewport=1000x950+0+0 -distort Perspective "$distort" +repage -quality 92 "$out/photo.jpg"
corners=$(for c in "${corners_im[@]}"; do echo "$c" | awk -F, '{printf "%g,%g,", $1 - 0.5, $2 - 0.5}'; done)
corners=${corners%,}

echo "== rectify: the page back from the photo (corners $corners)"
# 850 wide; the height from the page's shape, as the corners show it (1099: letter's 850:1100 within 0.2%).
"${rectify[@]}" "$out/photo.jpg" "$out/page_rectified.png" --corners "$corners" --size 850x0 --overwrite
"${rectify[@]}" "$out/photo.jpg" "$out/page_rectified_linear.png" --corners "$corners" --size 850x0 --filter linear --overwrite

# A texture with every frequency: a 32-pixel checker with text over it.
oiiotool --pattern checker:width=32:height=32:color1=0.1,0.1,0.1:color2=0.9,0.9,0.85 256x256 3 \
  -d uint8 -o "$out/checker.png"
convert "$out/checker.png" "${font[@]}" -fill '#c03020' -pointsize 44 -annotate +18+140 "mipwarp" \
  PNG24:"$out/texture.png"

echo "== plane: the texture tiled to the horizon, every filter side by side"
"${plane[@]}" "$out/texture.png" "$out/plane_all.png" --filter all --size 480x300 --height 0.2 --pitch 12 --yaw 25 --overwrite

# The same through a MIPmapped .tx, its levels read from the file.
if command -v maketx >/dev/null; then
  maketx "$out/texture.png" -o "$out/texture.tx" >/dev/null
  echo "== plane: from the .tx made by maketx"
  "${plane[@]}" "$out/texture.tx" "$out/plane_tx.png" --size 480x300 --height 0.2 --pitch 12 --yaw 25 --overwrite
fi
echo "== results in $out"
ls "$out"
