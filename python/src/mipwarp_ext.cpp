// Python bindings of mipwarp (nanobind): numpy arrays in and out, with the
// argument order, keywords and constants of cv2.warpPerspective.
//
// Each call checks and wraps its arguments while holding the GIL (a numpy
// array becomes a cv::Mat header over the same memory, copied only when its
// pixels are not laid out row by row), runs the warp with the GIL released,
// and returns a new array that owns the cv::Mat the warp allocated.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <opencv2/mipwarp.hpp>

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace nb = nanobind;
using namespace nb::literals;
namespace mw = cv::mipwarp;

namespace {

// ---------------------------------------------------------------- images

//! The numpy dtypes mipwarp works in, with their OpenCV depths: the five it
//! filters, and int8 and int32 label maps, which (as in cv2) only
//! INTER_NEAREST warps. int64 is read as int32 (readImage).
const std::pair<nb::dlpack::dtype, int> kDepths[] = {
    {nb::dtype<uint8_t>(), CV_8U}, {nb::dtype<uint16_t>(), CV_16U}, {nb::dtype<int16_t>(), CV_16S},
    {nb::dtype<float>(), CV_32F},  {nb::dtype<double>(), CV_64F},   {nb::dtype<int8_t>(), CV_8S},
    {nb::dtype<int32_t>(), CV_32S},
};
const char *const kFilteredDtypes = "uint8, uint16, int16, float32 or float64";

bool isLabelDepth(int depth) { return depth == CV_8S || depth == CV_32S; }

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

//! str(obj) (nb::str converts only from a plain handle).
std::string text(nb::handle obj) { return nb::str(obj).c_str(); }

//! What a Python object is, for error messages: its dtype if it has one.
std::string describe(nb::handle obj) {
    if (nb::hasattr(obj, "dtype")) return "an array of dtype " + text(obj.attr("dtype"));
    return text(nb::type_name(obj.type()));
}

nb::object numpy() { return nb::module_::import_("numpy"); }

//! An image handed in from Python: the array that owns the pixels (kept alive
//! as long as the image) and a cv::Mat header over them.
struct Image {
    nb::ndarray<nb::ro, nb::device::cpu> array;
    cv::Mat mat;
    bool hasChannelAxis; //!< shaped (h, w, c) rather than (h, w)
};

// A cv::Mat can only describe rows of contiguous pixels at a positive,
// non-overlapping row step; any other layout (Fortran order, a reversed or
// column-strided slice, a broadcast) has to be copied.
template <typename Array>
bool rowsOfPixels(const Array &a, int cn) {
    const int64_t h = (int64_t)a.shape(0), w = (int64_t)a.shape(1);
    return (cn == 1 || a.stride(2) == 1) && (w == 1 || a.stride(1) == cn) && (h == 1 || a.stride(0) >= w * cn);
}

template <typename Array>
cv::Mat header(const Array &a, int depth, int cn) {
    const int h = (int)a.shape(0), w = (int)a.shape(1);
    const size_t step = h > 1 ? (size_t)a.stride(0) * a.itemsize() : cv::Mat::AUTO_STEP;
    return cv::Mat(h, w, CV_MAKETYPE(depth, cn), (void *)a.data(), step);
}

//! Casts `obj` to an array and checks its dtype and shape; `name` is the
//! argument's name in the messages.
template <typename Array>
Array readArray(nb::handle obj, const char *name, int &depth, int &cn) {
    Array a;
    nb::ndarray<nb::ro> readable;
    if (!nb::try_cast(obj, a) && nb::try_cast(obj, readable)) // only when Array must be writable
        throw nb::value_error(("mipwarp: " + std::string(name) + " must be a writable array").c_str());
    if (!a.is_valid() || (depth = depthOf(a.dtype())) < 0)
        throw nb::type_error(("mipwarp: " + std::string(name) + " must be a numpy array of dtype " + kFilteredDtypes +
                              " (or, with INTER_NEAREST, an int8, int32 or int64 label map), got " +
                              describe(obj)).c_str());
    if (a.ndim() != 2 && a.ndim() != 3)
        throw nb::value_error(("mipwarp: " + std::string(name) + " must be shaped (h, w) or (h, w, c), got " +
                               std::to_string(a.ndim()) + " dimensions").c_str());
    const size_t channels = a.ndim() == 3 ? a.shape(2) : 1;
    if (channels < 1 || channels > CV_CN_MAX)
        throw nb::value_error(("mipwarp: " + std::string(name) + " must have 1 to " + std::to_string(CV_CN_MAX) +
                               " channels, got " + std::to_string(channels)).c_str());
    cn = (int)channels;
    if (a.shape(0) == 0 || a.shape(1) == 0 || a.shape(0) > INT_MAX || a.shape(1) > INT_MAX)
        throw nb::value_error(("mipwarp: " + std::string(name) + " must have between 1 and INT_MAX rows and columns, got " +
                               std::to_string(a.shape(0)) + "x" + std::to_string(a.shape(1))).c_str());
    return a;
}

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

Image readImage(nb::handle obj, const char *name = "src") {
    if (nb::hasattr(obj, "dtype") && obj.attr("dtype").equal(numpy().attr("int64")))
        return readImage(int32Labels(obj, name), name);
    int depth, cn;
    auto a = readArray<nb::ndarray<nb::ro, nb::device::cpu>>(obj, name, depth, cn);
    if (!rowsOfPixels(a, cn)) return readImage(numpy().attr("ascontiguousarray")(obj), name);
    cv::Mat mat = header(a, depth, cn);
    const bool hasChannelAxis = a.ndim() == 3;
    return {std::move(a), std::move(mat), hasChannelAxis};
}

//! `mat` as a numpy array of the given layout whose memory is kept alive by
//! `owner`; read-only when Flags has nb::ro.
template <typename... Flags>
nb::object toArray(const cv::Mat &mat, bool hasChannelAxis, nb::handle owner) {
    const size_t shape[3] = {(size_t)mat.rows, (size_t)mat.cols, (size_t)mat.channels()};
    const int64_t strides[3] = {(int64_t)(mat.step[0] / mat.elemSize1()), mat.channels(), 1};
    return nb::ndarray<nb::numpy, Flags...>(mat.data, hasChannelAxis ? 3 : 2, shape, owner, strides,
                                            dtypeOf(mat.depth()))
        .cast();
}

//! A new array that owns `mat` (the cv::Mat's reference count is held by a capsule),
//! shaped as cv2 returns a cv::Mat: (h, w) for one channel, (h, w, c) for more.
nb::object ownedArray(cv::Mat mat) {
    auto *kept = new cv::Mat(std::move(mat));
    nb::capsule owner(kept, [](void *p) noexcept { delete static_cast<cv::Mat *>(p); });
    return toArray<>(*kept, kept->channels() > 1, owner);
}

// ---------------------------------------------------------------- the pyramid

//! A level of a Mipmap: the caller's array where it is read-only, else a copy
//! of it. The upper levels are computed from level 0 once, so writing into a
//! shared level 0 afterwards would mix a new level 0 with old upper levels; a
//! read-only array (a memory map opened for reading, a.setflags(write=False))
//! is the caller's promise not to change it, and is shared.
Image readLevel(nb::handle obj, const char *name) {
    const std::string dtype = nb::hasattr(obj, "dtype") ? text(obj.attr("dtype")) : "";
    if (dtype == "int8" || dtype == "int32" || dtype == "int64")
        throw nb::type_error(("mipwarp: Mipmap: " + std::string(name) + " must be a numpy array of dtype " + kFilteredDtypes +
                              " (a pyramid filters; a label map warps with INTER_NEAREST from the array itself), "
                              "got " + describe(obj)).c_str());
    nb::ndarray<nb::device::cpu> writable;
    return readImage(nb::try_cast(obj, writable) ? numpy().attr("array")(obj) : nb::borrow(obj), name);
}

//! mipwarp.Mipmap: the C++ pyramid and the arrays its levels share (level 0
//! alone, unless the levels were given).
struct Pyramid {
    Image source;
    std::vector<Image> given; //!< every level of fromLevels, level 0 included
    mw::Mipmap mipmap;

    explicit Pyramid(Image image) : source(std::move(image)), mipmap(build(source.mat)) {}

    //! Level i as a read-only array that keeps its pixels alive by itself: a
    //! copy of the level's cv::Mat header (the pyramid's memory is reference
    //! counted) and, for a level taken from the caller, the caller's array. Not
    //! by the Mipmap: a Mipmap made of another one's levels held it through them
    //! and nanobind found the other one alive at exit ("leaked 1 instances",
    //! tests/python/test_mipmap_ownership.py).
    nb::object levelArray(int i) const {
        struct Pixels {
            cv::Mat mat;
            nb::ndarray<nb::ro, nb::device::cpu> array;
        };
        const cv::Mat &level = mipmap.level(i); // checks i
        const Image *taken = i == 0 ? &source : (size_t)i < given.size() ? &given[i] : nullptr;
        auto *kept = new Pixels{level, taken ? taken->array : nb::ndarray<nb::ro, nb::device::cpu>()};
        nb::capsule owner(kept, [](void *p) noexcept { delete static_cast<Pixels *>(p); });
        return toArray<nb::ro>(kept->mat, source.hasChannelAxis, owner);
    }

    static mw::Mipmap build(const cv::Mat &src) {
        nb::gil_scoped_release release;
        return mw::Mipmap(src);
    }

    //! Mipmap.fromLevels: the arrays as they are, checked by the C++ core.
    static Pyramid fromLevels(nb::handle levels) {
        // An array is a sequence of its rows, which would be taken for levels.
        if (!PySequence_Check(levels.ptr()) || PyUnicode_Check(levels.ptr()) || nb::hasattr(levels, "dtype"))
            throw nb::type_error(("mipwarp: levels must be a sequence of arrays, level 0 first (Mipmap(src) builds "
                                  "the pyramid of one image), got " + describe(levels)).c_str());
        std::vector<Image> images;
        std::vector<cv::Mat> mats;
        for (size_t i = 0, n = nb::len(levels); i < n; ++i) {
            images.push_back(readLevel(levels[i], ("levels[" + std::to_string(i) + "]").c_str()));
            mats.push_back(images.back().mat);
        }
        return Pyramid(std::move(images), mw::Mipmap::fromLevels(mats));
    }

private:
    Pyramid(std::vector<Image> levels, mw::Mipmap pyramid)
        : source(levels.front()), given(std::move(levels)), mipmap(std::move(pyramid)) {}
};

// ---------------------------------------------------------------- other arguments

//! M as a CV_64F matrix (any real array or nested list); the C++ core checks its size.
struct Matrix {
    nb::object array;
    cv::Mat mat;
};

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

//! A map of remap: a (h, w) or (h, w, 2) array of dtype float32, int16 or
//! uint16 as a cv::Mat header (an empty one for None); the C++ core checks
//! which combinations of the two maps are valid.
struct Map {
    nb::ndarray<nb::ro, nb::device::cpu> array;
    cv::Mat mat;
};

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

//! An integer argument; None gives `ifNone`, as cv2 gives an argument's default for None.
int readInt(nb::handle obj, const char *what, int ifNone = 0) {
    int v = ifNone;
    if (!obj.is_none() && !nb::try_cast(obj, v))
        throw nb::type_error(("mipwarp: " + std::string(what) + ", got " + describe(obj)).c_str());
    return v;
}

//! (width, height); None is cv2's default, the empty size.
cv::Size readSize(nb::handle obj) {
    const char *what = "dsize must be a (width, height) pair of integers";
    if (obj.is_none()) return cv::Size();
    if (!PySequence_Check(obj.ptr()) || PyUnicode_Check(obj.ptr()))
        throw nb::type_error(("mipwarp: " + std::string(what) + ", got " + describe(obj)).c_str());
    if (nb::len(obj) != 2)
        throw nb::value_error(("mipwarp: " + std::string(what) + ", got " + std::to_string(nb::len(obj)) + " values").c_str());
    return cv::Size(readInt(obj[0], what), readInt(obj[1], what));
}

//! A number fills the first channel only and a sequence its first 0 to 4 (None
//! none), the others being 0, as cv2 converts a Python object to cv::Scalar.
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

// ---------------------------------------------------------------- WarpParams keywords

//! A member of WarpParams as a keyword-only argument of the warp functions.
struct Keyword {
    const char *name;
    const char *type; //!< its Python type, for the signature: float, int, or the enum of its constants
    const char *doc;
    bool (*set)(mw::WarpParams &, nb::handle); //!< false if the value has the wrong type
    nb::object (*get)(const mw::WarpParams &); //!< as a float, an int or a member of its enum
};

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

// Adding a member to WarpParams means adding one line here.
const Keyword kKeywords[] = {
    keyword<&mw::WarpParams::filter, mw::FootprintFilter>(
        "filter", "FootprintFilter",
        "FILTER_GAUSSIAN (the paper; the pixel as a box), FILTER_TRILINEAR or FILTER_EWA (the smooth mode: the "
        "pixel as a Gaussian of radius 1 px)"),
    keyword<&mw::WarpParams::texels>(
        "texels", "int", "texels read per output pixel at the chosen pyramid level (the paper's M), in [1, 1024]"),
    // WarpParams::alpha's own text, word for word.
    keyword<&mw::WarpParams::alpha>("alpha", "float",
                                    "the paper's a in W = exp(-a d), in [0, 32]; 0, the best against the pixel's "
                                    "box, leaves the footprint's own weights"),
    keyword<&mw::WarpParams::lod, mw::LevelOfDetail>(
        "lod", "LevelOfDetail",
        "how FILTER_GAUSSIAN picks its level: LOD_AREA (the default) or LOD_PAPER (Eq. 1 exactly)"),
};

//! A default as Python source: an enum's member by its qualified name, else its repr.
std::string sourceOf(nb::handle value) {
    if (nb::hasattr(value, "name") && nb::hasattr(value, "value"))
        return text(nb::type_name(value.type())) + "." + text(value.attr("name"));
    return nb::repr(value).c_str();
}

mw::WarpParams readParams(const nb::kwargs &kwargs, const char *function) {
    mw::WarpParams params;
    for (auto [key, value] : kwargs) {
        const std::string name = nb::str(key).c_str();
        const auto k = std::find_if(std::begin(kKeywords), std::end(kKeywords),
                                    [&](const Keyword &k) { return name == k.name; });
        if (k == std::end(kKeywords))
            throw nb::type_error((std::string(function) + "() got an unexpected keyword argument '" + name + "'").c_str());
        if (!k->set(params, value))
            throw nb::type_error(("mipwarp: " + name + " must be of type " + k->type + ", got " + describe(value)).c_str());
    }
    return params;
}

// ---------------------------------------------------------------- the warps

//! The cv::Mat the warp writes to and whether it is `dst`'s memory.
struct Output {
    cv::Mat mat;
    bool intoDst = false;
};

//! As cv2 does with dst: an array of the output's size, dtype and channels is
//! filled (and returned); any other array is left as it is and a new image is
//! made, as for None. Like cv2, refuses a dst it cannot write in place.
Output outputFor(nb::handle dst, const Image &source, cv::Size size, int borderMode) {
    if (!dst.is_none()) {
        nb::ndarray<nb::device::cpu> d;
        nb::ndarray<nb::ro> readable;
        if (!nb::try_cast(dst, d)) {
            if (nb::try_cast(dst, readable)) throw nb::value_error("mipwarp: dst must be a writable array");
            throw nb::type_error(("mipwarp: dst must be a numpy array or None, got " + describe(dst)).c_str());
        }
        const int cn = d.ndim() == 3 ? (int)d.shape(2) : 1;
        if ((d.ndim() == 2 || d.ndim() == 3) && !rowsOfPixels(d, cn))
            throw nb::value_error("mipwarp: dst must hold its pixels row by row (C order, or a slice of rows and "
                                  "columns of such an array)");
        if (depthOf(d.dtype()) == source.mat.depth() && (d.ndim() == 2 || d.ndim() == 3) &&
            cn == source.mat.channels() && d.shape(0) == (size_t)size.height && d.shape(1) == (size_t)size.width)
            return {header(d, source.mat.depth(), cn), true};
    }
    // Pixels left untouched read 0 rather than whatever the allocation held.
    if (borderMode == cv::BORDER_TRANSPARENT && size.width > 0 && size.height > 0)
        return {cv::Mat::zeros(size, source.mat.type())};
    return {};
}

//! cv2 warps a label map (int8, int32, int64 read as int32) with INTER_NEAREST
//! only, and so does mipwarp, saying why.
void checkLabels(const Image &image, nb::handle src, int interpolation) {
    const int i = interpolation & cv::INTER_MAX;
    if (isLabelDepth(image.mat.depth()) && i != cv::INTER_NEAREST && i != cv::INTER_NEAREST_EXACT)
        throw nb::type_error(("mipwarp: src of dtype " + text(src.attr("dtype")) +
                              " warps only with INTER_NEAREST, as in cv2 (a label map); the other flags filter, "
                              "which needs " + kFilteredDtypes).c_str());
}

//! Runs a warp with the GIL released. An allocation that fails inside it (the
//! destination, or the rows of a destination too wide to filter) names dsize:
//! std::bad_alloc alone would not say which argument asked for the memory.
template <class Run>
void runWarp(cv::Size size, Run &&run) {
    try {
        nb::gil_scoped_release release;
        run();
    } catch (const std::bad_alloc &) {
        throw cv::Exception(cv::Error::StsNoMem, cv::format("dsize %dx%d: out of memory for the destination and the "
                                                            "warp's buffers", size.width, size.height),
                            "", "", 0);
    }
}

enum class Transform { Perspective, Affine };

//! cv2's own warpPerspective and warpAffine, taken when mipwarp is imported
//! (where cv2 can be imported and MIPWARP_CV2 is not 0): a call whose result
//! is OpenCV's own warp (mw::returnsOpenCVWarp) is cv2's call itself, cv2's
//! pixels at cv2's cost (its IPP and SIMD kernels included), not the OpenCV
//! build linked here. Only cv2's compiled functions are taken, never one that
//! a client put in their place (one that calls mipwarp would call itself).
//! The references are kept for the life of the process (a static nb::object
//! would be released after the interpreter).
struct Cv2Warps {
    PyObject *perspective = nullptr, *affine = nullptr;
    //! cv2 4.x's INTER_LINEAR rounds coordinates to 1/32 texel; 5.x's does not.
    bool fixedPointGrid = false;

    static Cv2Warps load() {
        Cv2Warps warps;
        const char *use = std::getenv("MIPWARP_CV2");
        if (use && std::string(use) == "0") return warps;
        PyObject *cv2 = PyImport_ImportModule("cv2");
        if (!cv2) {
            PyErr_Clear();
            return warps;
        }
        warps.perspective = compiled(cv2, "warpPerspective");
        warps.affine = compiled(cv2, "warpAffine");
        PyObject *version = PyObject_GetAttrString(cv2, "__version__");
        const char *text = version ? PyUnicode_AsUTF8(version) : nullptr;
        warps.fixedPointGrid = text && std::atoi(text) < 5;
        Py_XDECREF(version);
        PyErr_Clear();
        Py_DECREF(cv2);
        return warps;
    }

    static PyObject *compiled(PyObject *cv2, const char *name) {
        PyObject *f = PyObject_GetAttrString(cv2, name);
        if (f && PyCFunction_Check(f)) return f;
        Py_XDECREF(f);
        PyErr_Clear();
        return nullptr;
    }
};

Cv2Warps &cv2Warps() {
    static Cv2Warps warps;
    return warps;
}

//! cv2 5.1 crashes (a segmentation fault) on a destination 10^9 pixels wide:
//! a side beyond OpenCV's short coordinates stays mipwarp's own warp.
constexpr int kCv2Widest = 32767;

//! cv2's warpAffine (`affine`) or warpPerspective on these arguments, or an
//! invalid object where cv2 is not there, the destination is too large for
//! it, or it raises.
nb::object callCv2(bool affine, nb::handle src, nb::handle M, cv::Size dsize, nb::handle dst, int flags,
                   int borderMode, const cv::Scalar &borderValue) {
    PyObject *function = affine ? cv2Warps().affine : cv2Warps().perspective;
    if (!function || dsize.width > kCv2Widest || dsize.height > kCv2Widest) return nb::object();
    try {
        return nb::borrow(function)(src, M, nb::make_tuple(dsize.width, dsize.height), dst, flags, borderMode,
                                    nb::make_tuple(borderValue[0], borderValue[1], borderValue[2], borderValue[3]));
    } catch (nb::python_error &) {
        return nb::object();
    }
}

//! cv2's own warp for the pixels a partly minified call leaves to OpenCV
//! (mw::setOpenCVWarp: the rectangle of magnified pixels of a homography that
//! shrinks elsewhere), so that they are cv2's pixels as in a whole call, not
//! those of the OpenCV build linked here (OpenCV 4.6 rounds every point to
//! 1/32 texel where cv2 5.1's 8-bit kernels interpolate at the float point).
//! Called inside the warp, which runs without the GIL; false (the linked
//! OpenCV warps) where cv2 is not there or raises.
bool warpRegionByCv2(const cv::Mat &src, cv::Mat &dst, const cv::Matx33d &M, bool affine, int flags,
                     int borderMode, const cv::Scalar &borderValue) {
    nb::gil_scoped_acquire acquire;
    try {
        // A view of the source for the call's length (no owner: not copied).
        const nb::object from = toArray<nb::ro>(src, src.channels() > 1, nb::handle());
        const nb::object matrix = ownedArray(cv::Mat(M).rowRange(0, affine ? 2 : 3).clone());
        const nb::object warped = callCv2(affine, from, matrix, dst.size(), nb::none(), flags, borderMode, borderValue);
        if (!warped.is_valid()) return false;
        const Image image = readImage(warped, "cv2's warp");
        if (image.mat.size() != dst.size() || image.mat.type() != dst.type()) return false;
        image.mat.copyTo(dst);
        return true;
    } catch (const std::exception &) { // the result not an array readImage takes
        return false;
    }
}

template <Transform transform>
nb::object warp(nb::handle src, nb::handle M, nb::handle dsizeArg, nb::handle dst, nb::handle flagsArg,
                nb::handle borderModeArg, nb::handle borderValueArg, const nb::kwargs &kwargs) {
    const char *function = transform == Transform::Perspective ? "warpPerspective" : "warpAffine";
    Pyramid *pyramid = nb::isinstance<Pyramid>(src) ? nb::cast<Pyramid *>(src) : nullptr;
    Image image;
    if (!pyramid) image = readImage(src);
    const Matrix matrix = readMatrix(M);
    const cv::Size dsize = readSize(dsizeArg);
    const int flags = readInt(flagsArg, "flags must be an INTER_* integer", cv::INTER_LINEAR);
    const int borderMode = readInt(borderModeArg, "borderMode must be a BORDER_* integer", cv::BORDER_CONSTANT);
    const cv::Scalar borderValue = readScalar(borderValueArg);
    const mw::WarpParams params = readParams(kwargs, function);

    if (!pyramid) checkLabels(image, src, flags);
    const Image &source = pyramid ? pyramid->source : image;
    const cv::Size size = dsize.empty() ? source.mat.size() : dsize;
    if (mw::returnsOpenCVWarp(source.mat.size(), source.mat.type(), matrix.mat, dsize, flags, borderMode, params,
                              transform == Transform::Affine)) {
        // A Mipmap's level 0 as a read-only view (the Mipmap keeps it), so that
        // a pyramid and its array give the same pixels.
        const nb::object from = pyramid ? toArray<nb::ro>(pyramid->mipmap.level(0), source.hasChannelAxis, src)
                                        : nb::borrow(src);
        // Where cv2 does not take it, mipwarp warps (and reports) itself.
        if (nb::object result = callCv2(transform == Transform::Affine, from, matrix.array, size, dst, flags,
                                        borderMode, borderValue))
            return result;
    }
    Output out = outputFor(dst, source, size, borderMode);
    runWarp(size, [&] {
        const auto run = [&](const auto &from) {
            if constexpr (transform == Transform::Perspective)
                mw::warpPerspective(from, out.mat, matrix.mat, dsize, flags, borderMode, borderValue, params);
            else
                mw::warpAffine(from, out.mat, matrix.mat, dsize, flags, borderMode, borderValue, params);
        };
        if (pyramid) run(pyramid->mipmap);
        else run(source.mat);
    });
    return out.intoDst ? nb::borrow(dst) : ownedArray(std::move(out.mat));
}

// The array types of the signatures (and so of the stub), by what each argument accepts.
const std::string kFilteredTypes = "numpy.uint8 | numpy.uint16 | numpy.int16 | numpy.float32 | numpy.float64";
const std::string kLevel = "numpy.typing.NDArray[" + kFilteredTypes + "]";
const std::string kImage = "numpy.typing.NDArray[" + kFilteredTypes + " | numpy.int8 | numpy.int32 | numpy.int64]";
const std::string kMap = "numpy.typing.NDArray[numpy.float32 | numpy.int16 | numpy.uint16]";
const std::string kResult = "numpy.typing.NDArray[typing.Any]";
const std::string kBorderValue = "float | collections.abc.Sequence[float] | None";

//! The signature shown by help() and written to the stub: `head` (the
//! positional arguments) and the keyword-only filter options from kKeywords.
std::string signature(const std::string &head) {
    std::string s = head + ", *";
    const mw::WarpParams defaults;
    for (const Keyword &k : kKeywords)
        s += std::string(", ") + k.name + ": " + k.type + " = " + sourceOf(k.get(defaults));
    return s + ") -> " + kResult;
}

std::string warpSignature(const char *function) {
    return signature(std::string("def ") + function + "(src: " + kImage + " | Mipmap, M: numpy.typing.ArrayLike, " +
                     "dsize: tuple[int, int] | None, dst: " + kResult + " | None = None, " +
                     "flags: int | None = INTER_LINEAR, borderMode: int | None = BORDER_CONSTANT, " +
                     "borderValue: " + kBorderValue + " = 0");
}

//! The end of every warp's docstring: the filter options and what it returns.
std::string optionsDoc() {
    std::string doc = "\n\nFilter options, keyword only:";
    for (const Keyword &k : kKeywords) doc += std::string("\n") + k.name + ": " + k.doc;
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

template <Transform transform>
void defineWarp(nb::module_ &m, const char *function, const char *summary) {
    // None is let through to the argument readers, whose messages are clearer than nanobind's.
    m.def(function, &warp<transform>, "src"_a.none(), "M"_a.none(), "dsize"_a.none(), "dst"_a.none() = nb::none(),
          "flags"_a.none() = (int)cv::INTER_LINEAR, "borderMode"_a.none() = (int)cv::BORDER_CONSTANT,
          "borderValue"_a.none() = 0,
          "kwargs"_a, nb::sig(warpSignature(function).c_str()), warpDoc(summary).c_str());
}

nb::object remap(nb::handle src, nb::handle map1Arg, nb::handle map2Arg, nb::handle interpolationArg, nb::handle dst,
                 nb::handle borderModeArg, nb::handle borderValueArg, const nb::kwargs &kwargs) {
    Pyramid *pyramid = nb::isinstance<Pyramid>(src) ? nb::cast<Pyramid *>(src) : nullptr;
    Image image;
    if (!pyramid) image = readImage(src);
    const Map map1 = readMap(map1Arg, "map1"), map2 = readMap(map2Arg, "map2");
    const int interpolation = readInt(interpolationArg, "interpolation must be an INTER_* integer");
    const int borderMode = readInt(borderModeArg, "borderMode must be a BORDER_* integer", cv::BORDER_CONSTANT);
    const cv::Scalar borderValue = readScalar(borderValueArg);
    const mw::WarpParams params = readParams(kwargs, "remap");

    if (!pyramid) checkLabels(image, src, interpolation);

    const Image &source = pyramid ? pyramid->source : image;
    Output out = outputFor(dst, source, map1.mat.size(), borderMode);
    // The maps are read while dst is written.
    for (nb::handle map : {map1Arg, map2Arg})
        if (out.intoDst && !map.is_none() && nb::cast<bool>(numpy().attr("may_share_memory")(dst, map)))
            throw nb::value_error("mipwarp: dst must not share memory with map1 or map2");
    runWarp(map1.mat.size(), [&] {
        if (pyramid)
            mw::remap(pyramid->mipmap, out.mat, map1.mat, map2.mat, interpolation, borderMode, borderValue, params);
        else mw::remap(source.mat, out.mat, map1.mat, map2.mat, interpolation, borderMode, borderValue, params);
    });
    return out.intoDst ? nb::borrow(dst) : ownedArray(std::move(out.mat));
}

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

// cv2's values, read from the same OpenCV headers cv2 is built from.
#define MIPWARP_CONSTANT(scope, name) std::pair<const char *, int>(#name, (int)scope::name)
const std::pair<const char *, int> kConstants[] = {
    MIPWARP_CONSTANT(cv, INTER_NEAREST),       MIPWARP_CONSTANT(cv, INTER_LINEAR),
    MIPWARP_CONSTANT(cv, INTER_CUBIC),         MIPWARP_CONSTANT(cv, INTER_AREA),
    MIPWARP_CONSTANT(cv, INTER_LANCZOS4),      MIPWARP_CONSTANT(cv, INTER_LINEAR_EXACT),
    MIPWARP_CONSTANT(cv, INTER_NEAREST_EXACT), MIPWARP_CONSTANT(cv, WARP_INVERSE_MAP),
    MIPWARP_CONSTANT(cv, BORDER_CONSTANT),     MIPWARP_CONSTANT(cv, BORDER_REPLICATE),
    MIPWARP_CONSTANT(cv, BORDER_REFLECT),      MIPWARP_CONSTANT(cv, BORDER_WRAP),
    MIPWARP_CONSTANT(cv, BORDER_REFLECT_101),  MIPWARP_CONSTANT(cv, BORDER_REFLECT101),
    MIPWARP_CONSTANT(cv, BORDER_DEFAULT),      MIPWARP_CONSTANT(cv, BORDER_TRANSPARENT),
};
#undef MIPWARP_CONSTANT

//! The core's message in Python words: its first line, the filter options named
//! as the keywords they are here (the C++ API's params.texels is texels=), and
//! the value CV_Check reports on its last line ("'p.texels' is 0"), as numpy
//! and cv2's Python-side checks say what they got. The C++ message spans
//! "<what>:", the expression, "where" and the value, each line quoted with "> ".
std::string pythonMessage(const std::string &err) {
    std::vector<std::string> lines;
    std::istringstream in(err);
    for (std::string line; std::getline(in, line);) lines.push_back(line.substr(line.rfind("> ", 0) == 0 ? 2 : 0));
    if (lines.empty()) return err;
    std::string first = lines.front();
    if (lines.size() > 1 && !first.empty() && first.back() == ':') first.pop_back();
    if (first.rfind("params.", 0) == 0) first.erase(0, 7);
    const std::string &last = lines.back();
    const size_t is = last.find("' is ");
    if (lines.size() > 1 && is != std::string::npos) first += ", got " + last.substr(is + 5);
    return first;
}

} // namespace

NB_MODULE(_mipwarp, m) {
    m.doc() = "The compiled core of mipwarp; import mipwarp instead.";
    cv2Warps() = Cv2Warps::load(); // before any client can put mipwarp's warps in cv2's place
    if (cv2Warps().perspective && cv2Warps().affine) mw::setOpenCVWarp(warpRegionByCv2, cv2Warps().fixedPointGrid);

    // Type problems are caught above, before the core runs; what the core
    // rejects is a value (flags, border, M not finite, an option out of range),
    // or a label map's depth under a filtering interpolation (a dtype).
    nb::register_exception_translator([](const std::exception_ptr &p, void *) {
        try {
            std::rethrow_exception(p);
        } catch (const cv::Exception &e) {
            const std::string message = "mipwarp: " + pythonMessage(e.err);
            PyErr_SetString(e.code == cv::Error::StsNoMem  ? PyExc_MemoryError
                            : e.code == cv::Error::BadDepth ? PyExc_TypeError
                                                            : PyExc_ValueError,
                            message.c_str());
        }
    });

    for (const auto &[name, value] : kConstants) m.attr(name) = value;
    // The filter options' constants as enums of their own (int subclasses, so
    // that an int works as well), exported to the module as cv2 exports its own.
    nb::enum_<mw::FootprintFilter>(m, "FootprintFilter", nb::is_arithmetic(),
                                   "How each output pixel is filtered over its footprint (the filter keyword).")
        .value("FILTER_GAUSSIAN", mw::FILTER_GAUSSIAN, "the paper: quad footprint, weights exp(-alpha d)")
        .value("FILTER_TRILINEAR", mw::FILTER_TRILINEAR, "classic MIPmap: bilinear on the two levels around the footprint")
        .value("FILTER_EWA", mw::FILTER_EWA, "the smooth mode: elliptical weighted average of the pixel's Gaussian")
        .export_values();
    nb::enum_<mw::LevelOfDetail>(m, "LevelOfDetail", nb::is_arithmetic(),
                                 "How FILTER_GAUSSIAN chooses its pyramid level (the lod keyword).")
        .value("LOD_PAPER", mw::LOD_PAPER, "the paper exactly: Eq. 1 and the texels whose centres lie inside the quad")
        .value("LOD_AREA", mw::LOD_AREA, "the finest level whose quad covers at most texels texels, by its area")
        .export_values();

    nb::class_<Pyramid>(m, "Mipmap", R"(A MIPmap pyramid of an image: build it once, warp it many times.

Level 0 is a copy of the source array, or the array itself where it is
read-only (a.setflags(write=False), a memory map opened for reading): the upper
levels are made from it once, so a level 0 that changed later would not match
them. Level i+1 halves level i, rounding up, down to 1x1.
A Mipmap is immutable and may be shared by any number of threads.)")
        .def(
            "__init__", [](Pyramid *self, nb::handle src) { new (self) Pyramid(readLevel(src, "src")); }, "src"_a,
            nb::sig(("def __init__(self, src: " + kLevel + ") -> None").c_str()),
            "Builds the pyramid of src, a (h, w) or (h, w, c) array (c = 1..512) of dtype uint8, uint16, int16, "
            "float32 or float64. The work runs with the GIL released.")
        .def_static("fromLevels", &Pyramid::fromLevels, "levels"_a,
                    nb::sig(("def fromLevels(levels: collections.abc.Sequence[" + kLevel + "]) -> Mipmap").c_str()),
                    R"(Wraps a pyramid made elsewhere, such as the MIP levels of a .tx file made by maketx.

levels: level 0 first, each an array as Mipmap(src) takes; every next level
    is ((w + 1) // 2, (h + 1) // 2) of the one before, of the same dtype and
    channels, and the last one is 1x1 (maketx rounds odd sizes down: such a
    pyramid is rejected). Each level is copied, or shared where the array is
    read-only, as in Mipmap(src); its texels are used as they are.
Raises TypeError for an argument that is not a sequence of arrays of a
supported dtype, ValueError for levels whose sizes or types do not fit.)")
        .def_prop_ro(
            "levels", [](const Pyramid &p) { return p.mipmap.levels(); },
            "The number of levels, the source included.")
        .def(
            "level",
            [](const Pyramid &p, int i) { return p.levelArray(i); },
            "i"_a, nb::sig(("def level(self, i: int) -> " + kResult).c_str()),
            "Level i (0 being the source) as a read-only array of the source's dtype and channel layout, "
            "sharing the pyramid's memory.");

    defineWarp<Transform::Perspective>(m, "warpPerspective",
                                       "Applies a perspective transformation (3x3 M) with footprint filtering.");
    defineWarp<Transform::Affine>(m, "warpAffine",
                                  "Applies an affine transformation (2x3 M) with footprint filtering.");

    m.def("remap", &remap, "src"_a.none(), "map1"_a.none(), "map2"_a.none(), "interpolation"_a.none(),
          "dst"_a.none() = nb::none(), "borderMode"_a.none() = (int)cv::BORDER_CONSTANT, "borderValue"_a.none() = 0,
          "kwargs"_a,
          nb::sig(signature("def remap(src: " + kImage + " | Mipmap, map1: " + kMap + ", map2: " + kMap +
                            " | None, interpolation: int | None, dst: " + kResult + " | None = None, " +
                            "borderMode: int | None = BORDER_CONSTANT, borderValue: " + kBorderValue + " = 0")
                      .c_str()),
          (kRemapDoc + kBorderDoc + optionsDoc()).c_str());

    m.def("setNumThreads", &cv::setNumThreads, "nthreads"_a,
          "Sets the number of threads of mipwarp's own OpenCV thread pool (not cv2's, which is a separate "
          "copy of OpenCV). nthreads means what it means to cv2.setNumThreads: 0 disables threading, a "
          "negative value restores the default.");
    m.def("getNumThreads", &cv::getNumThreads,
          "The number of threads of mipwarp's own OpenCV thread pool (see setNumThreads).");
}
