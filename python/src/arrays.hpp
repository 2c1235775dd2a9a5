// numpy arrays in and out: an array handed in becomes a cv::Mat header over
// the same memory (copied only where its pixels are not laid out row by row),
// and a cv::Mat handed out becomes an array that keeps it alive.
#ifndef MIPWARP_PY_ARRAYS_HPP
#define MIPWARP_PY_ARRAYS_HPP

#include "common.hpp"

#include <climits>

namespace mipwarp_py {

//! The dtypes mipwarp filters, for messages.
extern const char *const kFilteredDtypes;

//! int8 and int32 label maps, which (as in cv2) only INTER_NEAREST warps.
inline bool isLabelDepth(int depth) { return depth == CV_8S || depth == CV_32S; }

//! The OpenCV depth of a numpy dtype mipwarp takes, or -1.
int depthOf(nb::dlpack::dtype dtype);
nb::dlpack::dtype dtypeOf(int depth);

//! str(obj) (nb::str converts only from a plain handle).
std::string text(nb::handle obj);
//! What a Python object is, for error messages: its dtype if it has one.
std::string describe(nb::handle obj);
nb::object numpy();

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

//! `obj` as an image (an int64 label map read as int32, as cv2 reads it).
Image readImage(nb::handle obj, const char *name = "src");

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
nb::object ownedArray(cv::Mat mat);
//! A new array that owns `mat`, shaped (h, w, c) where `hasChannelAxis`, else (h, w) (one channel).
nb::object ownedArray(cv::Mat mat, bool hasChannelAxis);

} // namespace mipwarp_py

#endif
