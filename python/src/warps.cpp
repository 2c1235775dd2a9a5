#include "warps.hpp"

#include "arguments.hpp"
#include "cv2_bridge.hpp"
#include "pyramid.hpp"

#include <utility>

namespace mipwarp_py {
namespace {

//! The cv::Mat the warp writes to and whether it is `dst`'s memory.
struct Output {
    cv::Mat mat;
    bool intoDst = false;
};

//! As cv2 does with dst: an array of the output's size, dtype and channels is
//! filled (and returned); any other array is left as it is and a new image is
//! made (by the core, 0 where BORDER_TRANSPARENT leaves it), as for None.
//! Like cv2, refuses a dst it cannot write in place.
Output outputFor(nb::handle dst, const Image &source, cv::Size size) {
    if (dst.is_none()) return {};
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
    if (depthOf(d.dtype()) == source.mat.depth() && (d.ndim() == 2 || d.ndim() == 3) && cn == source.mat.channels() &&
        d.shape(0) == (size_t)size.height && d.shape(1) == (size_t)size.width)
        return {header(d, source.mat.depth(), cn), true};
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

//! Whether two images share any memory.
bool overlap(const cv::Mat &a, const cv::Mat &b) { return a.datastart < b.dataend && b.datastart < a.dataend; }

enum class Transform { Perspective, Affine };

//! The warp of `source` (src as an array, or level 0 of `pyramid`) under `plan`.
template <Transform transform>
nb::object warpSource(nb::handle src, const Image &source, Pyramid *pyramid, const Matrix &matrix,
                      const mw::WarpPlan &plan, nb::handle dst, int flags, int borderMode,
                      const cv::Scalar &borderValue) {
    constexpr bool affine = transform == Transform::Affine;
    const cv::Size size = plan.dsize();
    Output out = outputFor(dst, source, size);
    // A Mipmap's level 0 as a read-only view (the Mipmap keeps it), so that
    // a pyramid and its array give the same pixels.
    const auto levelZero = [&] {
        return pyramid ? toArray<nb::ro>(pyramid->mipmap.level(0), source.hasChannelAxis, src) : nb::borrow(src);
    };
    if (plan.path() == mw::WarpPlan::PATH_PREFILTER) {
        // FILTER_PREFILTER: the core blurs the plan's level without the GIL,
        // cv2 warps it (a new destination starts at 0, as the core's).
        cv::Mat blurred;
        runWarp(size, [&] {
            if (pyramid) mw::prefilterSource(pyramid->mipmap, blurred, plan, borderValue);
            else mw::prefilterSource(source.mat, blurred, plan, borderValue);
        });
        cv::Mat target = out.intoDst ? out.mat : cv::Mat::zeros(size, source.mat.type());
        if (warpRegionByCv2(ownedArray(blurred), plan, borderValue, target))
            return out.intoDst ? nb::borrow(dst) : ownedArray(std::move(target));
        // cv2 declined: the core blurs and warps (its openCVMatrix is the
        // blurred level's, so no region of level 0 goes to cv2 below).
    }
    if (plan.byOpenCV()) {
        // cv2's own call, into dst, or into a new array of zeros where
        // BORDER_TRANSPARENT leaves pixels (cv2 would not clear its own).
        const nb::object into = out.intoDst ? nb::borrow(dst)
                                : plan.borderMode() == cv::BORDER_TRANSPARENT
                                    ? ownedArray(cv::Mat::zeros(size, source.mat.type()))
                                    : nb::none();
        if (nb::object result = warpByCv2(affine, levelZero(), matrix.array, size, into, flags, borderMode, borderValue))
            return result;
    }
    // cv2 warps the plan's region first, into a destination apart from the
    // source, which the filter reads after (a dst that shares the source's
    // memory takes the result at the end).
    bool regionFilled = false;
    cv::Mat target = out.mat;
    if (plan.path() == mw::WarpPlan::PATH_FILTER && !plan.openCVRegion().empty()) {
        if (target.empty() || overlap(target, source.mat)) target = cv::Mat(size, source.mat.type());
        regionFilled = warpRegionByCv2(levelZero(), plan, borderValue, target);
    }
    runWarp(size, [&] {
        if (pyramid) mw::warpPlanned(pyramid->mipmap, target, plan, borderValue, regionFilled);
        else mw::warpPlanned(source.mat, target, plan, borderValue, regionFilled);
        if (out.intoDst && target.data != out.mat.data) target.copyTo(out.mat);
    });
    return out.intoDst ? nb::borrow(dst) : ownedArray(std::move(target));
}

//! WarpParams::linearLight: the same call on the source decoded to linear
//! light (cv2's part of it warped there by cv2 too), its result encoded back
//! into dst or a new array. Under BORDER_TRANSPARENT dst is decoded first, so
//! that the pixels the warp leaves come back as they were.
template <Transform transform>
nb::object warpInLinearLight(const Image &source, const Matrix &matrix, const mw::WarpPlan &plan, nb::handle dst,
                             int flags, int borderMode, const cv::Scalar &borderValue) {
    const cv::Size size = plan.dsize();
    const Output out = outputFor(dst, source, size);
    cv::Mat linear, linearDst;
    runWarp(size, [&] {
        mw::toLinearLight(source.mat, linear);
        if (out.intoDst && plan.borderMode() == cv::BORDER_TRANSPARENT) mw::toLinearLight(out.mat, linearDst);
    });
    const mw::WarpPlan linearPlan = plan.inLinearLight();
    const nb::object linearSrc = ownedArray(linear);
    const nb::object linearInto = linearDst.empty() ? nb::none() : ownedArray(linearDst);
    const Image linearResult = readImage(warpSource<transform>(linearSrc, readImage(linearSrc), nullptr, matrix,
                                                               linearPlan, linearInto, flags, borderMode,
                                                               mw::linearLightValue(borderValue, source.mat.type())));
    cv::Mat encoded = out.mat; // dst's own memory where it is filled
    runWarp(size, [&] { mw::fromLinearLight(linearResult.mat, encoded, source.mat.type()); });
    return out.intoDst ? nb::borrow(dst) : ownedArray(std::move(encoded));
}

template <Transform transform>
nb::object warp(nb::handle src, nb::handle M, nb::handle dsizeArg, nb::handle dst, nb::handle flagsArg,
                nb::handle borderModeArg, nb::handle borderValueArg, const nb::kwargs &kwargs) {
    constexpr bool affine = transform == Transform::Affine;
    const char *function = affine ? "warpAffine" : "warpPerspective";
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
    const mw::WarpPlan plan(source.mat.size(), source.mat.type(), matrix.mat, dsize, flags, borderMode, params, affine);
    // INTER_NEAREST copies codes, which the exact round trip would give back alike.
    if (params.linearLight && plan.path() != mw::WarpPlan::PATH_NEAREST)
        return warpInLinearLight<transform>(source, matrix, plan, dst, flags, borderMode, borderValue);
    return warpSource<transform>(src, source, pyramid, matrix, plan, dst, flags, borderMode, borderValue);
}

} // namespace

nb::object warpPerspective(nb::handle src, nb::handle M, nb::handle dsize, nb::handle dst, nb::handle flags,
                           nb::handle borderMode, nb::handle borderValue, const nb::kwargs &kwargs) {
    return warp<Transform::Perspective>(src, M, dsize, dst, flags, borderMode, borderValue, kwargs);
}

nb::object warpAffine(nb::handle src, nb::handle M, nb::handle dsize, nb::handle dst, nb::handle flags,
                      nb::handle borderMode, nb::handle borderValue, const nb::kwargs &kwargs) {
    return warp<Transform::Affine>(src, M, dsize, dst, flags, borderMode, borderValue, kwargs);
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
    Output out = outputFor(dst, source, map1.mat.size());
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

} // namespace mipwarp_py
