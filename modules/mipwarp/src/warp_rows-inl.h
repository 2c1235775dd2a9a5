// The row driver shared by every filter (WarpRows: a filter's row kernel
// where it offers one, then per pixel its status, the hand-over between
// interpolation and footprint filtering, and the saturating store), and the
// generic parts of each filter's entries (FilterKernels, kernel_entries-inl.h),
// compiled once per build in the filter's own file (kernels_gaussian.cpp,
// kernels_ewa.cpp, kernels_trilinear.cpp), so that the builds of the three
// filters compile side by side; warp_kernels.cpp dispatches to them.
#include "filter_setup.hpp"
#include "filters-inl.h"
#include "footprint_areas.hpp"
#include "footprint_source.hpp"
#include "kernel_builds.hpp"
#include "kernel_entries-inl.h"
#include "level_access-inl.h"
#include "level_of_detail-inl.h"
#include "padded_levels.hpp"
#include "pixel_lanes-inl.h"
#include "reconstruction-inl.h"

#include <algorithm>
#include <type_traits>
#include <vector>

#if defined(MIPWARP_WARP_ROWS_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_WARP_ROWS_INL_H
#undef MIPWARP_WARP_ROWS_INL_H
#else
#define MIPWARP_WARP_ROWS_INL_H
#endif

MIPWARP_SIMD_BEGIN

namespace {

//! f(T(), std::integral_constant<int, CN>()) for the depth T and the channel
//! count CN (1 to 4) of `type`.
template <class F>
void withType(int type, F&& f) {
    const auto withChannels = [&](auto t) {
        switch (CV_MAT_CN(type)) {
        case 1: return f(t, std::integral_constant<int, 1>());
        case 2: return f(t, std::integral_constant<int, 2>());
        case 3: return f(t, std::integral_constant<int, 3>());
        default: return f(t, std::integral_constant<int, 4>());
        }
    };
    withDepth(CV_MAT_DEPTH(type), withChannels);
}


//! The rows of `dst` under filter Filter<T, CN>, which offers apply(quad,
//! out), shadeRun(footprints, y, xs, out) returning the run of xs it shaded
//! itself, and kHandover (whether magnified pixels are handed to interpolation here).
template <typename T, int CN, template <typename, int> class Filter>
class WarpRows : public ParallelLoopBody {
public:
    using WT = WorkType<T>;
    using R = WT; //!< the geometry's precision

    WarpRows(const Texture<T, CN>& tex, const FilterSetup& setup, const FootprintSource& footprints, Mat& dst)
        : tex_(tex), filter_(tex, setup), setup_(setup), footprints_(footprints), dst_(dst) {}

    void operator()(const Range& rows) const override {
        std::vector<Quad_<R>> quads(dst_.cols);
        std::vector<uchar> status(dst_.cols);
        Filtered filtered{std::vector<WT>((size_t)dst_.cols * CN), std::vector<WT>((size_t)dst_.cols * CN),
                          std::vector<uchar>(dst_.cols)};
        const Rect& interpolated = setup_.interpolated;
        for (int y = rows.start; y < rows.end; ++y) {
            T* out = dst_.ptr<T>(y);
            // Pixels that only take the border, found in closed form, filled.
            const SourceRun near = footprints_.nearSource(y, Range(0, dst_.cols));
            fill(Range(0, near.xs.start), near.outside, out);
            fill(Range(near.xs.end, dst_.cols), near.outside, out);
            // OpenCV's interpolation already fills the pixels that hold at
            // most a texel in closed form; the rest, in the region, may too.
            const Range kept = y >= interpolated.y && y < interpolated.y + interpolated.height
                                   ? Range(std::max(interpolated.x, near.xs.start),
                                           std::min(interpolated.x + interpolated.width, near.xs.end))
                                   : Range(0, 0);
            // (Where the region and the pixels near the source do not meet,
            // kept is reversed: none.)
            const Range magnified =
                kept.size() <= 0 ? Range(near.xs.start, near.xs.start) : footprints_.atMostOneTexel(y, kept);
            shadeRow(y, Range(near.xs.start, magnified.start), kept, quads.data(), status.data(), filtered, out);
            shadeRow(y, Range(magnified.end, near.xs.end), kept, quads.data(), status.data(), filtered, out);
        }
    }

private:
    //! What the filter computed of a row's pixels together (FilterHooks::filterRun).
    struct Filtered {
        std::vector<WT> values, plains;
        std::vector<uchar> done;
    };

    //! Pixels xs of a row that all have status `outside`: the border value, or left as they are.
    void fill(Range xs, uchar outside, T* out) const {
        if (outside != FOOTPRINT_BORDER) return;
        T border[CN];
        for (int c = 0; c < CN; ++c) border[c] = saturate_cast<T>(tex_.borderValue()[c]);
        for (int x = xs.start; x < xs.end; ++x)
            for (int c = 0; c < CN; ++c) out[x * CN + c] = border[c];
    }

    //! Pixels xs of row y: the filter's row kernel where it offers one, the rest one by one.
    void shadeRow(int y, Range xs, Range kept, Quad_<R>* quads, uchar* status, Filtered& filtered, T* out) const {
        const Range run = filter_.shadeRun(footprints_, y, xs, out);
        shadePixels(y, Range(xs.start, run.start), kept, quads, status, filtered, out);
        shadePixels(y, Range(run.end, xs.end), kept, quads, status, filtered, out);
    }

    //! OpenCV's values of the pixels xs that hold them (`kept`), the
    //! hand-over's partner there, as plains with LANE_INTERPOLATED, so that
    //! the filter's lanes blend into them (FilterHooks::filterRun); done is 0
    //! for the others.
    void giveOpenCVs(Range xs, Range kept, Filtered& filtered, const T* out) const {
        std::fill(filtered.done.begin() + xs.start, filtered.done.begin() + xs.end, uchar(0));
        for (int x = std::max(xs.start, kept.start); x < std::min(xs.end, kept.end); ++x) {
            for (int c = 0; c < CN; ++c) filtered.plains[x * CN + c] = (WT)out[x * CN + c];
            filtered.done[x] = LANE_INTERPOLATED;
        }
    }

    //! `kept`: the pixels of the row that hold OpenCV's interpolation, left
    //! as they are where their footprints hold at most a texel.
    void shadePixels(int y, Range xs, Range kept, Quad_<R>* quads, uchar* status, Filtered& filtered, T* out) const {
        if (xs.size() <= 0) return;
        // The footprints of the row's projective run from the matrix, where
        // the filter takes them so; the others from the source.
        const ProjectiveRun run =
            filter_.takesMatrix() ? footprints_.projectiveRun(y, xs) : ProjectiveRun{Range(xs.end, xs.end), {}, false};
        const Range from = run.xs.empty() ? Range(xs.end, xs.end) : run.xs;
        giveOpenCVs(xs, kept, filtered, out);
        for (const Range part : {Range(xs.start, from.start), Range(from.end, xs.end)}) {
            if (part.empty()) continue;
            footprints_.row(y, part, quads, status);
            filter_.filterRun(quads + part.start, status + part.start, part.size(),
                              filtered.values.data() + part.start * CN, filtered.plains.data() + part.start * CN,
                              filtered.done.data() + part.start);
        }
        if (!from.empty())
            filter_.filterMatrixRun(run.toSource, y, from, quads, status, filtered.values.data(), filtered.plains.data(),
                                    filtered.done.data());
        for (int x = xs.start; x < xs.end; ++x) {
            const uchar done = filtered.done[x];
            if (done & LANE_FINAL) {
                for (int c = 0; c < CN; ++c) out[x * CN + c] = saturate_cast<T>(filtered.values[x * CN + c]);
                continue;
            }
            if (status[x] == FOOTPRINT_SKIP) continue;
            WT value[CN];
            const WT* value0 = done & LANE_FILTERED ? filtered.values.data() + x * CN : nullptr;
            const WT* plain0 = done & LANE_INTERPOLATED ? filtered.plains.data() + x * CN : nullptr;
            const bool interpolated = x >= kept.start && x < kept.end;
            // OpenCV interpolated the band's pixels too (the WarpPlan's region):
            // the hand-over's partner there.
            const T* openCVs = interpolated ? out + x * CN : nullptr;
            if (!shade(quads[x], status[x], interpolated, value0, plain0, openCVs, value)) continue;
            for (int c = 0; c < CN; ++c) out[x * CN + c] = saturate_cast<T>(value[c]);
        }
    }

    //! The pixel's value from its footprint; false where it is to stay as it
    //! is (`interpolated`: it holds OpenCV's interpolation, which a footprint
    //! of at most a texel keeps). `filtered` and `plain`: the filter's value
    //! and the interpolation where filterRun computed them, else null;
    //! `openCVs`: the pixel as OpenCV interpolated it, where that is the
    //! hand-over's partner, else null.
    bool shade(const Quad_<R>& q, uchar status, bool interpolated, const WT* filtered, const WT* plain,
               const T* openCVs, WT* value) const {
        if (status != FOOTPRINT_FILTER) {
            const WT* fill = status == FOOTPRINT_BORDER ? tex_.borderValue() : tex_.mean();
            for (int c = 0; c < CN; ++c) value[c] = fill[c];
            return true;
        }
        const auto take = [](const WT* from, WT* to) {
            for (int c = 0; c < CN; ++c) to[c] = from[c];
        };
        const auto filter = [&](WT* v) { return filtered ? take(filtered, v) : filter_.apply(q, v); };
        const auto interpolation = [&](WT* v) {
            if (plain) return take(plain, v);
            if (!openCVs) return interpolate(tex_, setup_.interpolation, q.centre.x, q.centre.y, v);
            for (int c = 0; c < CN; ++c) v[c] = (WT)openCVs[c];
        };
        if (!Filter<T, CN>::kHandover) return filter(value), true;
        // The hand-over (kHandoverEnd).
        const R area = quadArea(q);
        if (!(area > 1.0f)) {
            if (interpolated) return false;
            return interpolation(value), true;
        }
        filter(value);
        if (area < kHandoverEnd * kHandoverEnd) {
            WT blend[CN];
            interpolation(blend);
            const WT t = (WT)handoverShare(area);
            for (int c = 0; c < CN; ++c) value[c] = blend[c] + t * (value[c] - blend[c]);
        }
        return true;
    }

    const Texture<T, CN>& tex_;
    Filter<T, CN> filter_;
    const FilterSetup& setup_;
    const FootprintSource& footprints_;
    Mat& dst_;
};

//! The last level that a call through Filter reads on a destination of
//! `dsize`: where every footprint is one quad moved (an affine map,
//! FootprintSource::affineMap), the level its filter reads it at; where one
//! homography maps them (FootprintSource::pointMap), the level of a
//! footprint that bounds them all (largestFootprint); each grown by
//! kLevelSlack, so that no pixel's rounding (about 1e-7 of its size) takes
//! it further; the pyramid's top elsewhere (remap's maps, a horizon in view).
template <class Filter, typename R>
int lastLevelRead(const FootprintSource& footprints, Size dsize, const FilterSetup& setup, int top) {
    constexpr double kLevelSlack = 1.001;
    if (const glm::dmat3* affine = footprints.affineMap())
        return levelOf(Filter::levelRead(affineFootprint<R>(*affine, kLevelSlack), setup), top);
    Quad_<R> largest;
    const glm::dmat3* map = footprints.pointMap();
    if (map && largestFootprint(*map, dsize, kLevelSlack, largest)) return levelOf(Filter::levelRead(largest, setup), top);
    return top;
}

//! The rows of dst under Filter, on the levels the call reads.
template <typename T, int CN, template <typename, int> class Filter>
void runFiltered(const Mipmap& pyramid, const FootprintSource& footprints, Mat& dst, int borderMode,
                 const Scalar& borderValue, const FilterSetup& setup) {
    const int last = lastLevelRead<Filter<T, CN>, WorkType<T>>(footprints, dst.size(), setup, pyramid.levels() - 1);
    const Texture<T, CN> tex(pyramid, borderMode, borderValue, last,
                             levelMargin(footprints.pointMap(), pyramid.level(0).size(), dst.size(), borderMode, last));
    const double stripes = std::max(1.0, dst.total() / 16384.0);
    parallel_for_(Range(0, dst.rows), WarpRows<T, CN, Filter>(tex, setup, footprints, dst), stripes);
}

//! f(texture, T(), std::integral_constant<int, CN>()) for the pyramid's
//! Texture<T, CN> under `borderMode`, where its work type is float (the probes).
template <class F>
void withFloatTexture(const Mipmap& pyramid, F&& f, int borderMode = BORDER_REPLICATE) {
    const int depth = CV_MAT_DEPTH(pyramid.type());
    CV_CheckDepth(depth, depth == CV_8U || depth == CV_16U || depth == CV_32F, "the probes take 8U, 16U or 32F");
    withType(pyramid.type(), [&](auto t, auto cn) {
        using T = decltype(t);
        if constexpr (std::is_same<WorkType<T>, float>::value)
            f(Texture<T, decltype(cn)::value>(pyramid, borderMode, Scalar()), t, cn);
    });
}

//! Filter's RunWarp: one dispatch on depth and channels per call.
template <template <typename, int> class Filter>
void runWith(const Mipmap& pyramid, const FootprintSource& footprints, Mat& dst, int borderMode,
             const Scalar& borderValue, const FilterSetup& setup) {
    withType(dst.type(), [&](auto t, auto cn) {
        runFiltered<decltype(t), decltype(cn)::value, Filter>(pyramid, footprints, dst, borderMode, borderValue,
                                                              setup);
    });
}

template <template <typename, int> class Filter>
int levelsReadWith(const Mipmap& pyramid, const FootprintSource& footprints, Size dsize, const FilterSetup& setup) {
    const int top = pyramid.levels() - 1;
    int last = top;
    withDepth(CV_MAT_DEPTH(pyramid.type()), [&](auto t) {
        using T = decltype(t);
        last = lastLevelRead<Filter<T, 1>, WorkType<T>>(footprints, dsize, setup, top);
    });
    return last + 1;
}

template <template <typename, int> class Filter>
void blocksAndRowsWith(const Mipmap& pyramid, const FilterSetup& setup, const Quad* footprints, int count,
                       float* blocks, float* rows) {
    withFloatTexture(pyramid, [&](const auto& tex, auto t, auto cn) {
        constexpr int CN = decltype(cn)::value;
        const Filter<decltype(t), CN> filter(tex, setup);
        for (int i = 0; i < count; ++i) {
            filter.apply(footprints[i], blocks + i * CN);
            filter.applyByRows(footprints[i], rows + i * CN);
        }
    });
}

template <template <typename, int> class Filter>
void lanesWith(const Mipmap& pyramid, const FilterSetup& setup, const Quad* footprints, int count, float* values,
               float* plains, uchar* done, float* interpolated) {
    CV_CheckDepthEQ(CV_MAT_DEPTH(pyramid.type()), CV_8U, "filterRun takes pixels together in 8-bit pyramids");
    withType(pyramid.type(), [&](auto t, auto cn) {
        using T = decltype(t);
        constexpr int CN = decltype(cn)::value;
        if constexpr (std::is_same<T, uchar>::value) {
            const Texture<T, CN> tex(pyramid, BORDER_REPLICATE, Scalar());
            const std::vector<uchar> status(count, FOOTPRINT_FILTER);
            std::fill(done, done + count, uchar(0)); // no partner given (FilterHooks::filterRun)
            Filter<T, CN>(tex, setup).filterRun(footprints, status.data(), count, values, plains, done);
            for (int i = 0; i < count; ++i)
                interpolate(tex, INTER_LINEAR, footprints[i].centre.x, footprints[i].centre.y, interpolated + i * CN);
        }
    });
}

} // namespace

MIPWARP_SIMD_END

#endif
