#include "arguments.hpp"

#include <algorithm>
#include <type_traits>

using namespace nb::literals;

namespace mipwarp_py {

Matrix readMatrix(nb::handle obj) {
    // The common case, a C-ordered float64 2-D array, as it is: asarray and
    // ascontiguousarray would return it unchanged, at a microsecond each.
    nb::ndarray<nb::ro, const double, nb::ndim<2>, nb::c_contig, nb::device::cpu> direct;
    if (nb::try_cast(obj, direct, false))
        return {nb::borrow(obj), cv::Mat((int)direct.shape(0), (int)direct.shape(1), CV_64F, (void *)direct.data())};
    nb::object a;
    try {
        a = numpy().attr("asarray")(obj);
    } catch (nb::python_error &e) {
        const std::string message = "mipwarp: M must be a matrix of numbers: " + text(e.value());
        if (e.matches(PyExc_TypeError)) throw nb::type_error(message.c_str());
        throw nb::value_error(message.c_str());
    }
    const std::string kind = text(a.attr("dtype").attr("kind"));
    if (kind.size() != 1 || std::string("biuf").find(kind) == std::string::npos)
        throw nb::type_error(("mipwarp: M must hold real numbers, got " + describe(a)).c_str());
    // cv2 reads an (r, c, 1) array as an r x c matrix of one channel.
    const nb::tuple shape = nb::cast<nb::tuple>(a.attr("shape"));
    if (shape.size() == 3 && nb::cast<size_t>(shape[2]) == 1) a = a.attr("reshape")(shape[0], shape[1]);
    else if (shape.size() != 2)
        throw nb::value_error(("mipwarp: M must be a 2-D matrix, got shape " + text(shape)).c_str());
    a = numpy().attr("ascontiguousarray")(a, "dtype"_a = "float64");
    const auto m = nb::cast<nb::ndarray<nb::ro, const double, nb::ndim<2>, nb::c_contig>>(a);
    return {a, cv::Mat((int)m.shape(0), (int)m.shape(1), CV_64F, (void *)m.data())};
}

Map readMap(nb::handle obj, const char *name) {
    if (obj.is_none()) return {};
    nb::ndarray<nb::ro, nb::device::cpu> a;
    const std::string what = "mipwarp: " + std::string(name);
    if (!nb::try_cast(obj, a))
        throw nb::type_error((what + " must be a numpy array, got " + describe(obj)).c_str());
    const int depth = a.dtype() == nb::dtype<float>()      ? CV_32F
                      : a.dtype() == nb::dtype<int16_t>()  ? CV_16S
                      : a.dtype() == nb::dtype<uint16_t>() ? CV_16U
                                                           : -1;
    if (depth < 0)
        throw nb::type_error((what + " must be of dtype float32, int16 or uint16 (as cv2.remap takes), got " +
                              describe(obj)).c_str());
    const int cn = a.ndim() == 3 ? (int)a.shape(2) : 1;
    if ((a.ndim() != 2 && a.ndim() != 3) || cn < 1 || cn > 2 || a.shape(0) > INT_MAX || a.shape(1) > INT_MAX)
        throw nb::value_error((what + " must be shaped (h, w) or (h, w, 2), got " + text(obj.attr("shape"))).c_str());
    if (a.shape(0) == 0 || a.shape(1) == 0)
        throw nb::value_error((what + " is empty: its shape is " + text(obj.attr("shape"))).c_str());
    if (!rowsOfPixels(a, cn)) return readMap(numpy().attr("ascontiguousarray")(obj), name);
    cv::Mat mat = header(a, depth, cn);
    return {std::move(a), std::move(mat)};
}

int readInt(nb::handle obj, const char *what, int ifNone) {
    int v = ifNone;
    if (!obj.is_none() && !nb::try_cast(obj, v))
        throw nb::type_error(("mipwarp: " + std::string(what) + ", got " + describe(obj)).c_str());
    return v;
}

cv::Size readSize(nb::handle obj) {
    const char *what = "dsize must be a (width, height) pair of integers";
    if (obj.is_none()) return cv::Size();
    if (!PySequence_Check(obj.ptr()) || PyUnicode_Check(obj.ptr()))
        throw nb::type_error(("mipwarp: " + std::string(what) + ", got " + describe(obj)).c_str());
    if (nb::len(obj) != 2)
        throw nb::value_error(("mipwarp: " + std::string(what) + ", got " + std::to_string(nb::len(obj)) + " values").c_str());
    return cv::Size(readInt(obj[0], what), readInt(obj[1], what));
}

cv::Scalar readScalar(nb::handle obj) {
    const char *what = "borderValue must be a number or a sequence of up to 4 numbers";
    const auto wrongType = [&](nb::handle o) {
        return nb::type_error(("mipwarp: " + std::string(what) + ", got " + describe(o)).c_str());
    };
    double v;
    if (obj.is_none()) return cv::Scalar();
    if (PyUnicode_Check(obj.ptr())) throw wrongType(obj);
    // A Python number skips the look-up of ndim (a failed one costs a raised AttributeError).
    const bool number = PyLong_Check(obj.ptr()) || PyFloat_Check(obj.ptr());
    const bool zeroDimensional = !number && nb::hasattr(obj, "ndim") && nb::cast<int>(obj.attr("ndim")) == 0;
    if (number || !PySequence_Check(obj.ptr()) || zeroDimensional) {
        if (!nb::try_cast(obj, v)) throw wrongType(obj);
        return cv::Scalar(v);
    }
    const size_t n = nb::len(obj);
    if (n > 4)
        throw nb::value_error(("mipwarp: " + std::string(what) + ", got " + std::to_string(n) + " numbers").c_str());
    cv::Scalar s;
    for (size_t i = 0; i < n; ++i)
        if (!nb::try_cast(obj[i], s[(int)i])) throw wrongType(obj[i]);
    return s;
}

namespace {

//! The keyword of WarpParams::*Member; `Enum` is the type of its constants
//! where they have one (the member itself is an int, as in the C++ API).
template <auto Member, class Enum = void>
Keyword keyword(const char *name, const char *type, const char *doc) {
    return {name, type, doc,
            [](mw::WarpParams &p, nb::handle v) { return nb::try_cast(v, p.*Member); },
            [](const mw::WarpParams &p) {
                if constexpr (std::is_void_v<Enum>) return nb::cast(p.*Member);
                else return nb::cast(static_cast<Enum>(p.*Member));
            }};
}

} // namespace

// Adding a member to WarpParams means adding one line here.
const std::vector<Keyword> &keywords() {
    static const std::vector<Keyword> all = {
    keyword<&mw::WarpParams::filter, mw::FootprintFilter>(
        "filter", "FootprintFilter",
        "FILTER_GAUSSIAN (the paper; the pixel as a box), FILTER_TRILINEAR, FILTER_EWA (the smooth mode: the "
        "pixel as a Gaussian of radius 1 px) or FILTER_PREFILTER (the cheap filter: one blur, then cv2's "
        "interpolation)"),
    keyword<&mw::WarpParams::texels>(
        "texels", "int", "texels read per output pixel at the chosen pyramid level (the paper's M), in [1, 1024]"),
    // WarpParams::alpha's own text, word for word.
    keyword<&mw::WarpParams::alpha>("alpha", "float",
                                    "the paper's a in W = exp(-a d), in [0, 32]; 0, the best against the pixel's "
                                    "box, leaves the footprint's own weights"),
    keyword<&mw::WarpParams::lod, mw::LevelOfDetail>(
        "lod", "LevelOfDetail",
        "how FILTER_GAUSSIAN picks its level: LOD_AREA (the default) or LOD_PAPER (Eq. 1 exactly)"),
    keyword<&mw::WarpParams::linearLight>(
        "linearLight", "bool",
        "src holds sRGB codes (uint8 or uint16): decoded to linear light, warped and filtered there throughout "
        "(cv2's part too), encoded back to the nearest code; alpha (the last of 2 or 4 channels) stays linear "
        "and colour is premultiplied by it. False, the default, averages the codes as cv2 does"),
    };
    return all;
}

mw::WarpParams readParams(const nb::kwargs &kwargs, const char *function) {
    mw::WarpParams params;
    for (auto [key, value] : kwargs) {
        const std::string name = nb::str(key).c_str();
        const auto k = std::find_if(keywords().begin(), keywords().end(),
                                    [&](const Keyword &k) { return name == k.name; });
        if (k == keywords().end())
            throw nb::type_error((std::string(function) + "() got an unexpected keyword argument '" + name + "'").c_str());
        if (!k->set(params, value))
            throw nb::type_error(("mipwarp: " + name + " must be of type " + k->type + ", got " + describe(value)).c_str());
    }
    return params;
}

} // namespace mipwarp_py
