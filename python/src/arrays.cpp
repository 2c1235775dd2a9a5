#include "arrays.hpp"

#include <utility>

namespace mipwarp_py {
namespace {

//! The numpy dtypes mipwarp works in, with their OpenCV depths: the five it
//! filters, and int8 and int32 label maps, which (as in cv2) only
//! INTER_NEAREST warps. int64 is read as int32 (readImage).
const std::pair<nb::dlpack::dtype, int> kDepths[] = {
    {nb::dtype<uint8_t>(), CV_8U}, {nb::dtype<uint16_t>(), CV_16U}, {nb::dtype<int16_t>(), CV_16S},
    {nb::dtype<float>(), CV_32F},  {nb::dtype<double>(), CV_64F},   {nb::dtype<int8_t>(), CV_8S},
    {nb::dtype<int32_t>(), CV_32S},
};
} // namespace

const char *const kFilteredDtypes = "uint8, uint16, int16, float32 or float64";

int depthOf(nb::dlpack::dtype dtype) {
    for (const auto &[d, depth] : kDepths)
        if (d == dtype) return depth;
    return -1;
}

nb::dlpack::dtype dtypeOf(int depth) {
    for (const auto &[dtype, d] : kDepths)
        if (d == depth) return dtype;
    throw std::logic_error("mipwarp: no numpy dtype for this depth");
}

std::string text(nb::handle obj) { return nb::str(obj).c_str(); }

std::string describe(nb::handle obj) {
    if (nb::hasattr(obj, "dtype")) return "an array of dtype " + text(obj.attr("dtype"));
    return text(nb::type_name(obj.type()));
}

nb::object numpy() { return nb::module_::import_("numpy"); }

namespace {

//! An int64 array as int32, as cv2 reads it, but only where no label changes:
//! cv2 4 wraps values outside int32 around silently.
nb::object int32Labels(nb::handle obj, const char *name) {
    if (nb::cast<size_t>(obj.attr("size")) == 0) return obj.attr("astype")(numpy().attr("int32"));
    const nb::object limits = numpy().attr("iinfo")(numpy().attr("int32"));
    const nb::object low = obj.attr("min")(), high = obj.attr("max")();
    if (low < limits.attr("min") || high > limits.attr("max"))
        throw nb::value_error(("mipwarp: " + std::string(name) + " of dtype int64 is warped as int32, as cv2 warps "
                               "it, but holds labels outside int32's range: " + text(low) + " to " + text(high))
                                  .c_str());
    return obj.attr("astype")(numpy().attr("int32"));
}

} // namespace

Image readImage(nb::handle obj, const char *name) {
    if (nb::hasattr(obj, "dtype") && obj.attr("dtype").equal(numpy().attr("int64")))
        return readImage(int32Labels(obj, name), name);
    int depth, cn;
    auto a = readArray<nb::ndarray<nb::ro, nb::device::cpu>>(obj, name, depth, cn);
    if (!rowsOfPixels(a, cn)) return readImage(numpy().attr("ascontiguousarray")(obj), name);
    cv::Mat mat = header(a, depth, cn);
    const bool hasChannelAxis = a.ndim() == 3;
    return {std::move(a), std::move(mat), hasChannelAxis};
}

nb::object ownedArray(cv::Mat mat) {
    const bool hasChannelAxis = mat.channels() > 1;
    return ownedArray(std::move(mat), hasChannelAxis);
}

nb::object ownedArray(cv::Mat mat, bool hasChannelAxis) {
    auto *kept = new cv::Mat(std::move(mat));
    nb::capsule owner(kept, [](void *p) noexcept { delete static_cast<cv::Mat *>(p); });
    return toArray<>(*kept, hasChannelAxis, owner);
}

} // namespace mipwarp_py
