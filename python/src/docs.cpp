#include "docs.hpp"

#include "arguments.hpp"
#include "arrays.hpp"

namespace mipwarp_py {
namespace {

//! A default as Python source: an enum's member by its qualified name, else its repr.
std::string sourceOf(nb::handle value) {
    if (nb::hasattr(value, "name") && nb::hasattr(value, "value"))
        return text(nb::type_name(value.type())) + "." + text(value.attr("name"));
    return nb::repr(value).c_str();
}

const std::string kFilteredTypes = "numpy.uint8 | numpy.uint16 | numpy.int16 | numpy.float32 | numpy.float64";

} // namespace

const std::string kLevel = "numpy.typing.NDArray[" + kFilteredTypes + "]";
const std::string kImage = "numpy.typing.NDArray[" + kFilteredTypes + " | numpy.int8 | numpy.int32 | numpy.int64]";
const std::string kMap = "numpy.typing.NDArray[numpy.float32 | numpy.int16 | numpy.uint16]";
const std::string kResult = "numpy.typing.NDArray[typing.Any]";
const std::string kBorderValue = "float | collections.abc.Sequence[float] | None";

std::string signature(const std::string &head) {
    std::string s = head + ", *";
    const mw::WarpParams defaults;
    for (const Keyword &k : keywords())
        s += std::string(", ") + k.name + ": " + k.type + " = " + sourceOf(k.get(defaults));
    return s + ") -> " + kResult;
}

std::string warpSignature(const char *function) {
    return signature(std::string("def ") + function + "(src: " + kImage + " | Mipmap, M: numpy.typing.ArrayLike, " +
                     "dsize: tuple[int, int] | None, dst: " + kResult + " | None = None, " +
                     "flags: int | None = INTER_LINEAR, borderMode: int | None = BORDER_CONSTANT, " +
                     "borderValue: " + kBorderValue + " = 0");
}

namespace {

//! The end of every warp's docstring: the filter options and what it returns.
std::string optionsDoc() {
    std::string doc = "\n\nFilter options, keyword only:";
    for (const Keyword &k : keywords()) doc += std::string("\n") + k.name + ": " + k.doc;
    return doc + R"(

Returns dst if it was filled, else a new array of the dtype of src, shaped
(h, w) for one channel and (h, w, c) for more, as cv2 returns it. Raises
TypeError for an argument of the wrong type or dtype and ValueError for a wrong
shape or value. The warp runs with the GIL released.)";
}

//! The arguments after dst, the same in every function.
const std::string kBorderDoc = R"(
borderMode: a BORDER_* value; with BORDER_TRANSPARENT pixels mapped outside
    src are left as they are in dst (0 in a new array).
borderValue: the BORDER_CONSTANT colour; like cv2, a number sets the first
    channel and the others are 0, a sequence sets channel by channel (None or
    () is 0).
None for an argument that has a default means that default, as in cv2.)";

} // namespace

std::string warpDoc(const char *summary) {
    return std::string(summary) + R"(

Same arguments and conventions as the cv2 function of the same name (pixel
centres at integers, dsize as (width, height), WARP_INVERSE_MAP, border modes),
but every output pixel is filtered over its footprint in the source, read on a
MIPmap pyramid, so minification does not alias.

src: a (h, w) or (h, w, c) array (c = 1..512) of dtype uint8, uint16, int16,
    float32 or float64, any strides, or a Mipmap built once to warp it many times.
M: the transformation matrix, any array of real numbers or nested list.
dsize: (width, height) of the output; (0, 0) means the size of src.
dst: an array of the output's size and the dtype and channels of src is filled
    and returned; for None, or any other array (left as it is), a new one.
flags: an INTER_* value, optionally | WARP_INVERSE_MAP; cv2's constants work
    too. INTER_NEAREST is cv2's nearest-neighbour warp to the bit, never
    filtered; the others reconstruct where a pixel is smaller than a texel.
    M is inverted as cv2 inverts it: a singular M is warped as cv2 warps it.)" +
           kBorderDoc + optionsDoc();
}

namespace {

const char *const kRemapDoc = R"(Applies a generic geometrical transformation with footprint filtering.

Same arguments and conventions as cv2.remap: dst(x, y) = src(map1(x, y),
map2(x, y)), so the maps of cv2.initUndistortRectifyMap,
cv2.fisheye.initUndistortRectifyMap or cv2.convertMaps work unchanged. Every
output pixel is filtered over its footprint in the source, the pixel's square
mapped through the maps (its corners interpolated from neighbouring entries;
seams, invalid entries and the maps' edges fall back to one-sided
differences), so where the maps shrink the image it does not alias.

src: a (h, w) or (h, w, c) array (c = 1..512) of dtype uint8, uint16, int16,
    float32 or float64, any strides, or a Mipmap built once to warp it many times.
map1: the x coordinates, (h, w) float32; or the points, (h, w, 2) float32; or
    the fixed-point points of cv2.convertMaps, (h, w, 2) int16.
map2: the y coordinates, (h, w) float32, with a float32 x map; None with
    float32 points; with int16 points, the (h, w) uint16 subpixel index of
    cv2.convertMaps, or None for integer points.
interpolation: an INTER_* value; cv2's constants work too; None is 0
    (INTER_NEAREST), as in cv2. INTER_NEAREST is cv2.remap's copy, to the bit;
    the others reconstruct where a pixel is smaller than a texel.
dst: an array of the maps' size and the dtype and channels of src is filled
    and returned; for None, or any other array (left as it is), a new one.)";

} // namespace

std::string remapSignature() {
    return signature("def remap(src: " + kImage + " | Mipmap, map1: " + kMap + ", map2: " + kMap +
                     " | None, interpolation: int | None, dst: " + kResult + " | None = None, " +
                     "borderMode: int | None = BORDER_CONSTANT, borderValue: " + kBorderValue + " = 0");
}

std::string remapDoc() { return kRemapDoc + kBorderDoc + optionsDoc(); }

} // namespace mipwarp_py
