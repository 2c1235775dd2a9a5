// The arguments as cv2 takes them: M (any array of real numbers), remap's
// maps, integers and None for their defaults, dsize, borderValue, and the
// filter's options as keyword-only arguments (WarpParams).
#ifndef MIPWARP_PY_ARGUMENTS_HPP
#define MIPWARP_PY_ARGUMENTS_HPP

#include "arrays.hpp"

#include <vector>

namespace mipwarp_py {

//! M as a CV_64F matrix (any real array or nested list); the C++ core checks its size.
struct Matrix {
    nb::object array;
    cv::Mat mat;
};

Matrix readMatrix(nb::handle obj);

//! A map of remap: a (h, w) or (h, w, 2) array of dtype float32, int16 or
//! uint16 as a cv::Mat header (an empty one for None); the C++ core checks
//! which combinations of the two maps are valid.
struct Map {
    nb::ndarray<nb::ro, nb::device::cpu> array;
    cv::Mat mat;
};

Map readMap(nb::handle obj, const char *name);

//! An integer argument; None gives `ifNone`, as cv2 gives an argument's default for None.
int readInt(nb::handle obj, const char *what, int ifNone = 0);
//! (width, height); None is cv2's default, the empty size.
cv::Size readSize(nb::handle obj);
//! A number fills the first channel only and a sequence its first 0 to 4 (None
//! none), the others being 0, as cv2 converts a Python object to cv::Scalar.
cv::Scalar readScalar(nb::handle obj);

//! A member of WarpParams as a keyword-only argument of the warp functions.
struct Keyword {
    const char *name;
    const char *type; //!< its Python type, for the signature: float, int, or the enum of its constants
    const char *doc;
    bool (*set)(mw::WarpParams &, nb::handle); //!< false if the value has the wrong type
    nb::object (*get)(const mw::WarpParams &); //!< as a float, an int or a member of its enum
};

//! Every member of WarpParams as its keyword, in the signatures' order.
const std::vector<Keyword> &keywords();
//! The keywords given, as WarpParams; `function` names the call in messages.
mw::WarpParams readParams(const nb::kwargs &kwargs, const char *function);

} // namespace mipwarp_py

#endif
