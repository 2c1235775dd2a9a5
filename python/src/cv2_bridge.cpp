#include "cv2_bridge.hpp"

#include "arrays.hpp"

#include <cstdlib>

namespace mipwarp_py {
namespace {

//! cv2 5.1 crashes (a segmentation fault) on a destination 10^9 pixels wide:
//! a side beyond OpenCV's short coordinates stays mipwarp's own warp.
constexpr int kCv2Widest = 32767;

//! The module's `_cv2`, set once at import (loadCv2) and kept for the life of
//! the process (a static nb::object would be released after the
//! interpreter); read with the GIL held.
PyObject *bridge = Py_None;

//! cv2.<name> where it is a compiled function, else None.
nb::object compiled(nb::handle cv2, const char *name) {
    nb::object f = nb::getattr(cv2, name, nb::none());
    return PyCFunction_Check(f.ptr()) ? f : nb::none();
}

} // namespace

void loadCv2(nb::module_ &m) {
    m.attr("_cv2") = nb::none();
    const char *use = std::getenv("MIPWARP_CV2");
    if (use && std::string(use) == "0") return;
    nb::object cv2;
    try {
        cv2 = nb::module_::import_("cv2");
    } catch (nb::python_error &e) {
        if (!e.matches(PyExc_ImportError)) throw;
        return;
    }
    const nb::object perspective = compiled(cv2, "warpPerspective"), affine = compiled(cv2, "warpAffine");
    if (perspective.is_none() || affine.is_none()) return;
    const nb::object space = nb::module_::import_("types").attr("SimpleNamespace")(
        nb::arg("warpPerspective") = perspective, nb::arg("warpAffine") = affine,
        nb::arg("error") = cv2.attr("error"));
    m.attr("_cv2") = space;
    bridge = space.inc_ref().ptr();
}

nb::object warpByCv2(bool affine, nb::handle src, nb::handle M, cv::Size dsize, nb::handle dst, int flags,
                     int borderMode, const cv::Scalar &borderValue) {
    if (bridge == Py_None || dsize.width > kCv2Widest || dsize.height > kCv2Widest) return nb::object();
    const nb::handle cv2(bridge);
    const nb::object function = cv2.attr(affine ? "warpAffine" : "warpPerspective");
    try {
        return function(src, M, nb::make_tuple(dsize.width, dsize.height), dst, flags, borderMode,
                        nb::make_tuple(borderValue[0], borderValue[1], borderValue[2], borderValue[3]));
    } catch (nb::python_error &e) {
        if (!e.matches(cv2.attr("error"))) throw;
        return nb::object(); // cv2 declines: mipwarp's own warp
    }
}

bool warpRegionByCv2(nb::handle src, const mw::WarpPlan &plan, const cv::Scalar &borderValue, cv::Mat &dst) {
    const cv::Rect region = plan.openCVRegion();
    const nb::object matrix = ownedArray(cv::Mat(plan.openCVMatrix()).rowRange(0, plan.affine() ? 2 : 3).clone());
    const nb::object warped = warpByCv2(plan.affine(), src, matrix, region.size(), nb::none(), plan.openCVFlags(),
                                        plan.borderMode(), borderValue);
    if (!warped.is_valid()) return false;
    const Image image = readImage(warped, "cv2's warp");
    if (image.mat.size() != region.size() || image.mat.type() != dst.type())
        throw nb::type_error(("mipwarp: cv2's warp of the region returned " + describe(warped) + " of shape " +
                              text(warped.attr("shape")) + ", not the region's pixels").c_str());
    image.mat.copyTo(dst(region));
    return true;
}

} // namespace mipwarp_py
