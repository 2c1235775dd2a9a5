#include "linear_light.hpp"

#include "arguments.hpp"
#include "arrays.hpp"
#include "docs.hpp"

using namespace nb::literals;

namespace mipwarp_py {
namespace {

//! The depth of an encoded dtype (numpy.uint8 or numpy.uint16, or their names).
int encodedDepth(nb::handle dtype) {
    const std::string name = text(numpy().attr("dtype")(dtype).attr("name"));
    if (name == "uint8") return CV_8U;
    if (name == "uint16") return CV_16U;
    throw nb::type_error(("mipwarp: sRGB codes are uint8 or uint16, got dtype " + name).c_str());
}

nb::object toLinearLight(nb::handle src) {
    const Image image = readImage(src);
    cv::Mat linear;
    {
        nb::gil_scoped_release release;
        mw::toLinearLight(image.mat, linear);
    }
    return ownedArray(std::move(linear), image.hasChannelAxis);
}

nb::object fromLinearLight(nb::handle src, nb::handle dtype) {
    const Image image = readImage(src);
    const int type = CV_MAKETYPE(encodedDepth(dtype), image.mat.channels());
    cv::Mat encoded;
    {
        nb::gil_scoped_release release;
        mw::fromLinearLight(image.mat, encoded, type);
    }
    return ownedArray(std::move(encoded), image.hasChannelAxis);
}

nb::tuple linearLightValue(nb::handle value, nb::handle dtype, int channels) {
    if (channels < 1 || channels > CV_CN_MAX)
        throw nb::value_error(("mipwarp: channels must be in [1, " + std::to_string(CV_CN_MAX) + "]").c_str());
    const cv::Scalar v = mw::linearLightValue(readScalar(value), CV_MAKETYPE(encodedDepth(dtype), channels));
    return nb::make_tuple(v[0], v[1], v[2], v[3]);
}

} // namespace

void defineLinearLight(nb::module_ &m) {
    const std::string codes = "numpy.typing.NDArray[numpy.uint8 | numpy.uint16]",
                      linear = "numpy.typing.NDArray[numpy.uint16 | numpy.float32]";
    m.def("toLinearLight", &toLinearLight, "src"_a, nb::sig(("def toLinearLight(src: " + codes + ") -> " + linear).c_str()),
          "Decodes an sRGB-encoded uint8 or uint16 image to linear light (IEC 61966-2-1), as the warps' "
          "linearLight=True does: uint16 (0 to 65535) for uint8 without alpha, float32 (0 to 1) otherwise, "
          "the same shape. The last of 2 or 4 channels is alpha: scaled linearly to [0, 1], and the colour "
          "is multiplied by it (premultiplied in linear light). fromLinearLight inverts it exactly.");
    m.def("fromLinearLight", &fromLinearLight, "src"_a, "dtype"_a,
          nb::sig(("def fromLinearLight(src: " + linear + ", dtype: numpy.typing.DTypeLike) -> " + codes).c_str()),
          "Encodes a linear image made by toLinearLight (and warped) back to sRGB codes of dtype (uint8 or "
          "uint16), each the nearest code to the exact encoding; colour is divided by alpha first (alpha 0 "
          "gives colour 0).");
    m.def("linearLightValue", &linearLightValue, "value"_a, "dtype"_a, "channels"_a,
          nb::sig(("def linearLightValue(value: " + kBorderValue +
                   ", dtype: numpy.typing.DTypeLike, channels: int) -> tuple[float, float, float, float]").c_str()),
          "A borderValue in codes of dtype (uint8 or uint16) for an image of `channels` channels, decoded as "
          "toLinearLight decodes a pixel: the borderValue of the same warp of the linear image.");
}

} // namespace mipwarp_py
