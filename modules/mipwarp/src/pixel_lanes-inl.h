// FILTER_GAUSSIAN's 8-bit pixels with lanes = pixels: a row's neighbouring
// pixels taken together, one per lane, from the set-up (the quad's area, its
// level of detail, edges and texel bounds: Eqs. 1-5) to the sum of Eq. 2, and
// the hand-over's bilinear value beside it, so that nothing is done one pixel
// at a time but the store. The per-pixel block kernel (filter_gaussian-inl.h,
// lanes = texels) spent half its work on the set-up and left most lanes of a
// group empty on the 3-5 texel wide footprints of the mild shrinks (issue
// 25's profile); here every lane is a pixel, and each texel of a window is
// one step for all of them.
//
// The arithmetic is the per-pixel kernels', lane by lane: the same quad
// measures, level, edges and bounds, each texel's weight from its edges'
// distances (EdgeCoverage::weightsAt) to the bit, fused multiply-adds where
// the build has them; but the texels are summed in row order instead of per
// place of a group, which moves a float's last places
// (FastPaths.GaussianLanesMatchTheRowScan compares the two within that).
// The bilinear value is bilinear()'s to the bit, and the footprints from
// the matrix HomographyFootprints::rows's.
#include "edge_functions-inl.h"
#include "filters-inl.h"
#include "footprint_areas.hpp"
#include "footprint_source.hpp"
#include "level_of_detail-inl.h"

#include <algorithm>

#if defined(MIPWARP_PIXEL_LANES_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_PIXEL_LANES_INL_H
#undef MIPWARP_PIXEL_LANES_INL_H
#else
#define MIPWARP_PIXEL_LANES_INL_H
#endif

MIPWARP_SIMD_BEGIN

//! Whether a row's projective run is projected in the lanes (LaneQuads from
//! the matrix, two halves of doubles): on every build of more than one lane.
constexpr bool kMatrixInLanes = HWY_TARGET != HWY_SCALAR;

//! What a lane's pixel got (FilterHooks::filterRun's done[x]).
enum LaneResult : uchar {
    LANE_FILTERED = 1,     //!< values: the footprint filter's
    LANE_INTERPOLATED = 2, //!< plains: the bilinear reconstruction at the projected centre
    LANE_FINAL = 4         //!< values: the pixel's, the hand-over's blend of the two done
};

//! What the lanes kernel needs of the call's Gaussian filter.
struct LaneLimits {
    int texels;    //!< M
    float maxSide; //!< the longest box side read at stride 1 (GaussianFilter::maxSide_)
    double budget; //!< texels a footprint may hold at stride 1 (GaussianFilter::budget_)
};

//! The widest and tallest window of texels, at its level, that a pixel takes
//! here: the block kernel's widest block (kMaxColumns), 14 x 14 texels of a
//! quad with the tent's reach. A window costs its lanes W H steps, where the
//! block kernel costs a pixel about 7 + H ceil(W / kBlockLanes) group steps
//! of 8 times the work (callgrind, AVX2): the lanes are the cheaper up to
//! 16 x 16. Larger footprints (thin ones, long at their level) take the
//! per-pixel kernel.
constexpr int kLaneWindow = 16;

using LaneD = BlockD;
using LaneV = BlockV;
using LaneDI = hn::RebindToSigned<LaneD>;
using LaneVI = hn::Vec<LaneDI>;
constexpr int kLanes = kBlockLanes;

//! Up to kLanes footprints of a row, one per lane: corners, centres, areas
//! (quadArea) and which are to be filtered (FOOTPRINT_FILTER); past n the
//! last repeated, so that every lane holds a quad.
struct LaneQuads {
    LaneV cx, cy, px[4], py[4], area;
    hn::Mask<LaneD> filter;

    //! From a row's footprints and their statuses.
    LaneQuads(const Quad* quads, const uchar* status, int n) {
        const LaneD d;
        float cxs[kLanes], cys[kLanes], pxs[4][kLanes], pys[4][kLanes];
        int32_t toFilter[kLanes];
        for (int l = 0; l < kLanes; ++l) {
            const int x = std::min(l, n - 1);
            const Quad& q = quads[x];
            cxs[l] = q.centre.x, cys[l] = q.centre.y;
            for (int c = 0; c < 4; ++c) pxs[c][l] = q.p[c].x, pys[c][l] = q.p[c].y;
            toFilter[l] = l < n && status[x] == FOOTPRINT_FILTER ? -1 : 0;
        }
        cx = hn::LoadU(d, cxs), cy = hn::LoadU(d, cys);
        for (int c = 0; c < 4; ++c) px[c] = hn::LoadU(d, pxs[c]), py[c] = hn::LoadU(d, pys[c]);
        filter = hn::MaskFromVec(hn::BitCast(d, hn::LoadU(LaneDI(), toFilter)));
        keepFilteredOnly();
    }

#if HWY_TARGET != HWY_SCALAR
    //! The footprints of pixels x0 .. x0 + n - 1 of row y, all in the row's
    //! projective run (ProjectiveRun: FOOTPRINT_FILTER, unit squares under
    //! `toSource`), as HomographyFootprints::rows projects them, to the bit:
    //! pixel x's corners the points x -+ 1/2 of the lines y -+ 1/2 and its
    //! centre (x, y), each h0 + X dx divided by its w in double, then rounded
    //! to float. Two halves of doubles to a vector of floats.
    LaneQuads(const glm::dmat3& toSource, int y, int x0, int n) {
        const LaneD d;
        const hn::Half<LaneD> dh;
        const hn::Rebind<double, decltype(dh)> dd;
        constexpr int kHalf = kLanes / 2;
        const glm::dvec3 dx = toSource[0], top0 = toSource * glm::dvec3(-0.5, y - 0.5, 1.0),
                         bottom0 = toSource * glm::dvec3(-0.5, y + 0.5, 1.0), centre0 = toSource * glm::dvec3(0.0, y, 1.0);
        // Points h0 + X dx of lanes x0 + offset .. in (u, v), float.
        const auto line = [&](const glm::dvec3& h0, int offset, LaneV& u, LaneV& v) {
            hn::Vec<decltype(dh)> us[2], vs[2];
            for (int half = 0; half < 2; ++half) {
                const auto X = hn::Add(hn::Iota(dd, 0.0), hn::Set(dd, (double)(x0 + offset + half * kHalf)));
                const auto w = hn::Add(hn::Set(dd, h0.z), hn::Mul(X, hn::Set(dd, dx.z)));
                us[half] = hn::DemoteTo(dh, hn::Div(hn::Add(hn::Set(dd, h0.x), hn::Mul(X, hn::Set(dd, dx.x))), w));
                vs[half] = hn::DemoteTo(dh, hn::Div(hn::Add(hn::Set(dd, h0.y), hn::Mul(X, hn::Set(dd, dx.y))), w));
            }
            u = hn::Combine(d, us[1], us[0]), v = hn::Combine(d, vs[1], vs[0]);
        };
        line(top0, 0, px[0], py[0]);
        line(top0, 1, px[1], py[1]);
        line(bottom0, 1, px[2], py[2]);
        line(bottom0, 0, px[3], py[3]);
        line(centre0, 0, cx, cy);
        filter = hn::FirstN(d, n);
        keepFilteredOnly();
    }
#endif

    //! The quads of the lanes l < n whose done[l] is not LANE_FINAL (that the
    //! driver still shades), into quads[l].
    void store(const uchar* done, int n, Quad* quads) const {
        if (std::all_of(done, done + n, [](uchar r) { return (r & LANE_FINAL) != 0; })) return;
        const LaneD d;
        float cxs[kLanes], cys[kLanes], pxs[4][kLanes], pys[4][kLanes];
        hn::StoreU(cx, d, cxs), hn::StoreU(cy, d, cys);
        for (int c = 0; c < 4; ++c) hn::StoreU(px[c], d, pxs[c]), hn::StoreU(py[c], d, pys[c]);
        for (int l = 0; l < n; ++l) {
            if (done[l] & LANE_FINAL) continue;
            quads[l].centre = Vec2<float>(cxs[l], cys[l]);
            for (int c = 0; c < 4; ++c) quads[l].p[c] = Vec2<float>(pxs[c][l], pys[c][l]);
        }
    }

private:
    //! Lanes not filtered hold the unit square at the origin, and the area
    //! is set. Their own footprints may be anything (a NaN map entry, a point
    //! behind the horizon, a lane past the run), and the kernels convert every
    //! lane's coordinates to integers (Floor, ConvertTo) before they mask the
    //! lanes they take: of NaN or out of int32's range, undefined on Highway's
    //! SCALAR target. Stored quads (store) are filtered lanes' only.
    void keepFilteredOnly() {
        const LaneD d;
        const LaneV lo = hn::Set(d, -0.5f), hi = hn::Set(d, 0.5f);
        const LaneV cornerX[4] = {lo, hi, hi, lo}, cornerY[4] = {lo, lo, hi, hi};
        cx = hn::IfThenElseZero(filter, cx), cy = hn::IfThenElseZero(filter, cy);
        for (int c = 0; c < 4; ++c)
            px[c] = hn::IfThenElse(filter, px[c], cornerX[c]), py[c] = hn::IfThenElse(filter, py[c], cornerY[c]);
        setArea();
    }

    void setArea() {
        const LaneD d;
        area = hn::Mul(hn::Set(d, 0.5f), hn::Abs(hn::Sub(hn::Mul(hn::Sub(px[2], px[0]), hn::Sub(py[3], py[1])),
                                                          hn::Mul(hn::Sub(py[2], py[0]), hn::Sub(px[3], px[1])))));
    }
};

//! Whether the texels [i0, i1 + margin] x [j0, j1] lie inside `level` or
//! the `pad` texels around it (Texture::margin), margin the texels that a
//! 4-byte read of the last one reaches past it.
template <int CN>
HWY_INLINE hn::Mask<LaneD> readableLanes(const Mat& level, int pad, LaneVI i0, LaneVI i1, LaneVI j0, LaneVI j1) {
    const LaneDI di;
    constexpr int kMargin = 3 / CN;
    const auto lows = hn::And(hn::Gt(i0, hn::Set(di, -pad - 1)), hn::Gt(j0, hn::Set(di, -pad - 1)));
    const auto highs = hn::And(hn::Lt(hn::Add(i1, hn::Set(di, kMargin)), hn::Set(di, level.cols + pad)),
                               hn::Lt(j1, hn::Set(di, level.rows + pad)));
    return hn::RebindMask(LaneD(), hn::And(lows, highs));
}

//! readableLanes, and the window at most kLaneWindow texels square.
template <int CN>
HWY_INLINE hn::Mask<LaneD> windowInside(const Mat& level, int pad, LaneVI i0, LaneVI i1, LaneVI j0, LaneVI j1) {
    const LaneDI di;
    const LaneVI most = hn::Set(di, kLaneWindow);
    const auto fits = hn::And(hn::Lt(hn::Sub(i1, i0), most), hn::Lt(hn::Sub(j1, j0), most));
    return hn::And(hn::RebindMask(LaneD(), fits), readableLanes<CN>(level, pad, i0, i1, j0, j1));
}

//! The texels at byte offsets `at` from the level's first (negative ones
//! reach into its margin), channel c in
//! byte c of a lane's word; the caller checked readableLanes and that
//! offsets fit int32 (fitsOffsets).
HWY_INLINE LaneVI gatherTexels(const Mat& level, LaneVI at) {
    return hn::GatherOffset(LaneDI(), reinterpret_cast<const int32_t*>(level.data), at);
}
inline bool fitsOffsets(const Mat& level, int pad) {
    return (double)level.step[0] * (level.rows + pad + 1) < (double)INT32_MAX;
}

//! Channel ch of the gathered texels, as floats.
HWY_INLINE LaneV channelOf(LaneVI word, int ch) {
    const LaneVI value = ch == 0 ? word : hn::ShiftRightSame(word, 8 * ch);
    return hn::ConvertTo(LaneD(), hn::And(value, hn::Set(LaneDI(), 0xff)));
}

//! values[ch] into out[l CN + ch] and `result` into done[l] for each lane l < n in `lanes`.
template <int CN>
void storeLanes(const LaneV* values, hn::Mask<LaneD> lanes, uchar result, int n, float* out, uchar* done) {
    const LaneDI di;
    float lane[CN][kLanes];
    for (int ch = 0; ch < CN; ++ch) hn::StoreU(values[ch], LaneD(), lane[ch]);
    int32_t in[kLanes];
    hn::StoreU(hn::VecFromMask(di, hn::RebindMask(di, lanes)), di, in);
    for (int l = 0; l < n; ++l)
        if (in[l]) {
            done[l] |= result;
            for (int ch = 0; ch < CN; ++ch) out[l * CN + ch] = lane[ch][l];
        }
}

//! What bilinearLanes computed: bilinear() at the centres of `taken`.
template <int CN>
struct LanePlains {
    LaneV value[CN];
    hn::Mask<LaneD> taken;

    LanePlains() : taken(hn::FirstN(LaneD(), 0)) {}
};

//! bilinear() at level 0 of each centre to be filtered that the hand-over
//! interpolates (a footprint below kHandoverEnd^2 texels) and whose 2 x 2
//! texels lie inside the image: the same taps, weights and sums in the same
//! order (a tap of weight 0 adds +0, which bilinear() skips); into plains[l
//! CN + c] with LANE_INTERPOLATED in done[l].
template <int CN>
LanePlains<CN> bilinearLanes(const Texture<uchar, CN>& tex, const LaneQuads& q, int n, float* plains, uchar* done) {
    const LaneD d;
    const LaneDI di;
    LanePlains<CN> p;
    const Mat& image = tex.level(0);
    const LaneVI ix = hn::ConvertTo(di, hn::Floor(q.cx)), iy = hn::ConvertTo(di, hn::Floor(q.cy));
    const LaneV one = hn::Set(d, 1.0f);
    const auto handedOver = hn::And(q.filter, hn::Lt(q.area, hn::Set(d, kHandoverEnd * kHandoverEnd)));
    const auto take = hn::And(handedOver, readableLanes<CN>(image, tex.margin(), ix, hn::Add(ix, hn::Set(di, 1)), iy,
                                                            hn::Add(iy, hn::Set(di, 1))));
    if (hn::AllFalse(d, take) || !fitsOffsets(image, tex.margin())) return p;
    const LaneV fx = hn::Sub(q.cx, hn::ConvertTo(d, ix)), fy = hn::Sub(q.cy, hn::ConvertTo(d, iy));
    const LaneV wx[2] = {hn::Sub(one, fx), fx}, wy[2] = {hn::Sub(one, fy), fy};
    // Lanes not taken read the first taken one's texels.
    const LaneVI at = hn::Add(hn::Mul(iy, hn::Set(di, (int32_t)image.step[0])), hn::Mul(ix, hn::Set(di, CN)));
    int32_t ats[kLanes];
    hn::StoreU(at, di, ats);
    const LaneVI origin = hn::IfThenElse(hn::RebindMask(di, take), at, hn::Set(di, ats[hn::FindFirstTrue(d, take)]));
    LaneV sum[CN], weight = hn::Zero(d);
    for (int ch = 0; ch < CN; ++ch) sum[ch] = hn::Zero(d);
    for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) {
            const LaneV w = hn::Mul(wx[c], wy[r]);
            const LaneVI word = gatherTexels(image, hn::Add(origin, hn::Set(di, r * (int32_t)image.step[0] + c * CN)));
            for (int ch = 0; ch < CN; ++ch) sum[ch] = hn::Add(sum[ch], hn::Mul(w, channelOf(word, ch)));
            weight = hn::Add(weight, w);
        }
    const LaneV norm = hn::Div(one, weight);
    for (int ch = 0; ch < CN; ++ch) p.value[ch] = hn::Mul(sum[ch], norm);
    p.taken = take;
    storeLanes<CN>(p.value, take, LANE_INTERPOLATED, n, plains, done);
    return p;
}

//! ceilLog2 in every lane: ceil(log2(x)) of max(x, 1e-30) from its exponent bits.
HWY_INLINE LaneVI ceilLog2Lanes(LaneV x) {
    const LaneDI di;
    const LaneVI bits = hn::BitCast(di, hn::Max(x, hn::Set(LaneD(), 1e-30f)));
    return hn::Sub(hn::ShiftRight<23>(hn::Add(bits, hn::Set(di, 0x7fffff))), hn::Set(di, 127));
}

//! The level of the first lane in `take`, levelOf each lane's lambda, and
//! `take` narrowed to the lanes on it: a pixel on another takes the
//! per-pixel kernel.
HWY_INLINE int oneLevel(LaneVI lambda, int top, hn::Mask<LaneD>& take) {
    const LaneDI di;
    const LaneVI level = hn::Min(hn::Max(lambda, hn::Zero(di)), hn::Set(di, top));
    int32_t levels[kLanes];
    hn::StoreU(level, di, levels);
    const int k = levels[hn::FindFirstTrue(LaneD(), take)];
    take = hn::And(take, hn::RebindMask(LaneD(), hn::Eq(level, hn::Set(di, k))));
    return k;
}

//! The lanes' common window of texels on a level: each lane's own [i0, i1]
//! x [j0, j1] (lanes not taken the first taken one's), and what its rows
//! share per column: the texel's byte offset in its row (clamped to the
//! lane's last column) and whether the lane weighs it.
struct LaneWindow {
    LaneVI u0, u1, v0, v1;
    int width, height;
    LaneVI columnAt[kLaneWindow];
    LaneV columnIn[kLaneWindow];

    //! `take` has a lane, and every window it takes is at most kLaneWindow square.
    LaneWindow(hn::Mask<LaneD> take, LaneVI i0, LaneVI i1, LaneVI j0, LaneVI j1, int channels) {
        const LaneD d;
        const LaneDI di;
        int32_t bounds[4][kLanes];
        hn::StoreU(i0, di, bounds[0]), hn::StoreU(j0, di, bounds[1]);
        hn::StoreU(i1, di, bounds[2]), hn::StoreU(j1, di, bounds[3]);
        const intptr_t first = hn::FindFirstTrue(d, take);
        const auto keep = [&](LaneVI v, int which) {
            return hn::IfThenElse(hn::RebindMask(di, take), v, hn::Set(di, bounds[which][first]));
        };
        u0 = keep(i0, 0), v0 = keep(j0, 1), u1 = keep(i1, 2), v1 = keep(j1, 3);
        int32_t extent[2][kLanes];
        hn::StoreU(hn::Sub(u1, u0), di, extent[0]);
        hn::StoreU(hn::Sub(v1, v0), di, extent[1]);
        width = 1 + *std::max_element(extent[0], extent[0] + kLanes);
        height = 1 + *std::max_element(extent[1], extent[1] + kLanes);
        const LaneV takeV = hn::VecFromMask(d, take);
        for (int du = 0; du < width; ++du) {
            const LaneVI u = hn::Add(u0, hn::Set(di, du));
            columnAt[du] = hn::Mul(hn::Min(u, u1), hn::Set(di, channels));
            columnIn[du] = hn::And(takeV, hn::VecFromMask(d, hn::RebindMask(d, hn::Lt(u, hn::Add(u1, hn::Set(di, 1))))));
        }
    }

    //! Texel column du of the window, as floats.
    LaneV column(int du) const { return hn::ConvertTo(LaneD(), hn::Add(u0, hn::Set(LaneDI(), du))); }

    //! The window's texels of `image` summed per channel into sum[] with
    //! their weights into `weight`: rowWeights(v, vf) for each row v (vf as
    //! floats) returns the row's weightOf(du), the weight of its texel in
    //! column du (zero past the lane's own window, where the masks clear it).
    template <int CN, class RowWeights>
    HWY_INLINE void sum(const Mat& image, RowWeights&& rowWeights, LaneV* sums, LaneV& weight) const {
        const LaneD d;
        const LaneDI di;
        const LaneVI step = hn::Set(di, (int32_t)image.step[0]);
        for (int dv = 0; dv < height; ++dv) {
            const LaneVI v = hn::Add(v0, hn::Set(di, dv));
            const auto weightOf = rowWeights(v, hn::ConvertTo(d, v));
            const LaneV rowIn = hn::VecFromMask(d, hn::RebindMask(d, hn::Lt(v, hn::Add(v1, hn::Set(di, 1)))));
            const LaneVI rowAt = hn::Mul(hn::Min(v, v1), step);
            for (int du = 0; du < width; ++du) {
                const LaneV w = hn::And(weightOf(du), hn::And(rowIn, columnIn[du]));
                const LaneVI word = gatherTexels(image, hn::Add(rowAt, columnAt[du]));
                weight = hn::Add(weight, w);
                for (int ch = 0; ch < CN; ++ch) sums[ch] = hn::MulAdd(w, channelOf(word, ch), sums[ch]);
            }
        }
    }
};

//! Eq. 2's normalisation of the sums, as Accumulator::result (a pixel whose
//! texels all weigh nothing takes the per-pixel kernel's fallback), then the
//! hand-over's blend with `plains` in the band (WarpRows::shade): values[l
//! CN + c] with LANE_FILTERED in done[l], and LANE_FINAL where the value is
//! the pixel's (a footprint of at least kHandoverEnd^2 texels needs no blend).
template <int CN>
void finishLanes(const LaneV* sums, LaneV weight, hn::Mask<LaneD> take, LaneV area, const LanePlains<CN>& plains,
                 int n, float* values, uchar* done) {
    const LaneD d;
    const LaneV one = hn::Set(d, 1.0f);
    take = hn::And(take, hn::Gt(weight, hn::Zero(d)));
    const LaneV norm = hn::Div(one, weight);
    const auto band = hn::Lt(area, hn::Set(d, kHandoverEnd * kHandoverEnd));
    const LaneV t = hn::Div(hn::Sub(hn::Sqrt(area), one), hn::Set(d, kHandoverEnd - 1.0f));
    const auto blended = hn::And(band, plains.taken);
    LaneV value[CN];
    for (int ch = 0; ch < CN; ++ch) {
        const LaneV filtered = hn::Mul(sums[ch], norm), plain = plains.value[ch];
        value[ch] = hn::IfThenElse(blended, hn::Add(plain, hn::Mul(t, hn::Sub(filtered, plain))), filtered);
    }
    const auto whole = hn::And(take, hn::Or(hn::Not(band), blended));
    storeLanes<CN>(value, whole, uchar(LANE_FILTERED | LANE_FINAL), n, values, done);
    // In the band without the hand-over's interpolation: the filter's part only.
    storeLanes<CN>(value, hn::AndNot(whole, take), LANE_FILTERED, n, values, done);
}

//! FILTER_GAUSSIAN (GaussianFilter::scan's block kernel) for the footprints
//! of `q` to be filtered that hold more than a texel (the hand-over
//! interpolates the rest), on the level that the first of them reads, where
//! their windows lie inside it; the others are left to the per-pixel kernel.
template <bool kFlat, int CN>
void filterLanes(const Texture<uchar, CN>& tex, const LaneLimits& limits, const WeightTable& profile,
                 const LaneQuads& q, const LanePlains<CN>& plains, int n, float* values, uchar* done) {
    const LaneD d;
    const LaneDI di;
    const LaneV zero = hn::Zero(d), one = hn::Set(d, 1.0f);
    LaneV cx = q.cx, cy = q.cy, px[4], py[4];
    for (int c = 0; c < 4; ++c) px[c] = q.px[c], py[c] = q.py[c];
    const LaneV area = q.area;
    auto take = hn::And(q.filter, hn::Gt(area, one));
    if (hn::AllFalse(d, take)) return;

    // boundingBox, then lodArea's level (the area rule).
    LaneV loX = px[0], loY = py[0], hiX = px[0], hiY = py[0];
    for (int c = 1; c < 4; ++c) {
        loX = hn::Min(loX, px[c]), loY = hn::Min(loY, py[c]);
        hiX = hn::Max(hiX, px[c]), hiY = hn::Max(hiY, py[c]);
    }
    const LaneV side0 = hn::Max(hn::Sub(hiX, loX), hn::Sub(hiY, loY));
    const LaneVI byArea =
        hn::ShiftRight<1>(hn::Add(ceilLog2Lanes(hn::Div(area, hn::Set(d, (float)limits.texels))), hn::Set(di, 1)));
    const LaneVI bySide = ceilLog2Lanes(hn::Div(side0, hn::Set(d, limits.maxSide)));
    const int k = oneLevel(hn::Max(byArea, bySide), tex.top(), take);

    // quadAtLevel and boxAtLevel.
    if (k > 0) {
        const LaneV s = hn::Set(d, levelScale(k)), h = hn::Set(d, 0.5f);
        const auto toLevel = [&](LaneV v) { return hn::Sub(hn::Mul(hn::Add(v, h), s), h); };
        cx = toLevel(cx), cy = toLevel(cy);
        for (int c = 0; c < 4; ++c) px[c] = toLevel(px[c]), py[c] = toLevel(py[c]);
        loX = toLevel(loX), loY = toLevel(loY), hiX = toLevel(hiX), hiY = toLevel(hiY);
    }

    // EdgeCoverage::build: edge e from corner e to corner e + 1, its signed
    // distance a_e u + b_e v + c_e (positive inside) and 1 / its distance at the centre.
    LaneV a[4], b[4], c[4], invCentre[4];
    for (int e = 0; e < 4; ++e) {
        const LaneV ex = hn::Sub(px[(e + 1) & 3], px[e]), ey = hn::Sub(py[(e + 1) & 3], py[e]);
        const LaneV len2 = hn::Add(hn::Mul(ex, ex), hn::Mul(ey, ey)), len = hn::Sqrt(len2);
        const LaneV atCentre = hn::Sub(hn::Mul(ex, hn::Sub(cy, py[e])), hn::Mul(ey, hn::Sub(cx, px[e])));
        const LaneV absCentre = hn::Abs(atCentre);
        take = hn::And(take, hn::Gt(absCentre, hn::Mul(hn::Set(d, 1e-6f), len2)));
        const LaneV s = hn::Div(hn::IfThenElse(hn::Gt(atCentre, zero), one, hn::Set(d, -1.0f)), len);
        a[e] = hn::Sub(zero, hn::Mul(s, ey));
        b[e] = hn::Mul(s, ex);
        c[e] = hn::Mul(s, hn::Sub(hn::Mul(ey, px[e]), hn::Mul(ex, py[e])));
        invCentre[e] = hn::Div(len, absCentre);
    }

    // texelBounds within the tent's reach of one texel; the scan's
    // conditions for stride 1 (GaussianFilter::scan); the window, inside the level.
    const LaneVI i0 = hn::ConvertTo(di, hn::Ceil(hn::Sub(loX, one))), j0 = hn::ConvertTo(di, hn::Ceil(hn::Sub(loY, one)));
    const LaneVI i1 = hn::ConvertTo(di, hn::Floor(hn::Add(hiX, one))), j1 = hn::ConvertTo(di, hn::Floor(hn::Add(hiY, one)));
    const LaneVI cols = hn::Add(hn::Sub(i1, i0), hn::Set(di, 1)), rows = hn::Add(hn::Sub(j1, j0), hn::Set(di, 1));
    const LaneV side = hn::Max(hn::Sub(hiX, loX), hn::Sub(hiY, loY));
    take = hn::And(take, hn::Not(hn::Gt(side, hn::Set(d, limits.maxSide))));
    take = hn::And(take, hn::Le(hn::ConvertTo(d, hn::Mul(cols, rows)), hn::Set(d, (float)limits.budget)));
    const Mat& image = tex.level(k);
    take = hn::And(take, windowInside<CN>(image, tex.margin(), i0, i1, j0, j1));
    if (hn::AllFalse(d, take) || !fitsOffsets(image, tex.margin())) return;

    // Each texel's weight from its edges' distances a_e u + (b_e v + c_e),
    // a_e u once per column of the window (as the block kernel per group).
    const LaneWindow window(take, i0, i1, j0, j1, CN);
    LaneV columnAu[kLaneWindow][4];
    for (int du = 0; du < window.width; ++du)
        for (int e = 0; e < 4; ++e) columnAu[du][e] = hn::Mul(a[e], window.column(du));
    LaneV sums[CN], weight = zero;
    for (int ch = 0; ch < CN; ++ch) sums[ch] = zero;
    window.sum<CN>(image, [&](LaneVI, LaneV vf) {
        LaneV offset[4]; // Terms::setRow
        for (int e = 0; e < 4; ++e) offset[e] = hn::Add(hn::Mul(b[e], vf), c[e]);
        return [&, offset](int du) {
            const LaneV dist[4] = {hn::Add(columnAu[du][0], offset[0]), hn::Add(columnAu[du][1], offset[1]),
                                   hn::Add(columnAu[du][2], offset[2]), hn::Add(columnAu[du][3], offset[3])};
            return EdgeCoverage<float>::weightsAt<kFlat>(dist, invCentre, profile);
        };
    }, sums, weight);
    finishLanes<CN>(sums, weight, take, area, plains, n, values, done);
}

//! The hand-over's partners the driver gave (FilterHooks::filterRun):
//! plains[l CN + c] of the lanes l < n whose done[l] holds LANE_INTERPOLATED.
template <int CN>
LanePlains<CN> givenLanes(const LaneQuads& q, int n, const float* plains, const uchar* done) {
    const LaneD d;
    LanePlains<CN> p;
    HWY_ALIGN float given[kLanes], value[CN][kLanes];
    for (int l = 0; l < kLanes; ++l) {
        const bool has = l < n && (done[l] & LANE_INTERPOLATED);
        given[l] = has ? 1.0f : 0.0f;
        for (int ch = 0; ch < CN; ++ch) value[ch][l] = has ? plains[l * CN + ch] : 0.0f;
    }
    p.taken = hn::And(q.filter, hn::Gt(hn::Load(d, given), hn::Zero(d)));
    for (int ch = 0; ch < CN; ++ch) p.value[ch] = hn::Load(d, value[ch]);
    return p;
}

//! FilterHooks::filterRun for a filter whose group(lanes, plains, n, values,
//! done) takes up to kLanes pixels (filterLanes, ewaLanes), with the
//! hand-over's bilinear interpolation (bilinearLanes) where `linear`, else
//! the partners the driver gave (givenLanes).
template <int CN, class Group>
void filterRunInLanes(const Texture<uchar, CN>& tex, bool linear, const Quad* quads, const uchar* status, int n,
                      float* values, float* plains, uchar* done, Group&& group) {
    if (linear) std::fill(done, done + n, uchar(0));
    for (int x = 0; x < n; x += kLanes) {
        const int m = std::min(kLanes, n - x);
        const LaneQuads lanes(quads + x, status + x, m);
        const LanePlains<CN> interpolated = linear ? bilinearLanes(tex, lanes, m, plains + x * CN, done + x)
                                                   : givenLanes<CN>(lanes, m, plains + x * CN, done + x);
        group(lanes, interpolated, m, values + x * CN, done + x);
    }
}

#if HWY_TARGET != HWY_SCALAR
//! FilterHooks::filterMatrixRun likewise, the footprints from the matrix
//! (LaneQuads), and their quads stored for the pixels the driver still shades.
template <int CN, class Group>
void filterMatrixRunInLanes(const Texture<uchar, CN>& tex, bool linear, const glm::dmat3& toSource, int y, Range xs,
                            Quad* quads, uchar* status, float* values, float* plains, uchar* done, Group&& group) {
    std::fill(status + xs.start, status + xs.end, uchar(FOOTPRINT_FILTER));
    if (linear) std::fill(done + xs.start, done + xs.end, uchar(0));
    for (int x = xs.start; x < xs.end; x += kLanes) {
        const int m = std::min(kLanes, xs.end - x);
        const LaneQuads lanes(toSource, y, x, m);
        const LanePlains<CN> interpolated = linear ? bilinearLanes(tex, lanes, m, plains + x * CN, done + x)
                                                   : givenLanes<CN>(lanes, m, plains + x * CN, done + x);
        group(lanes, interpolated, m, values + x * CN, done + x);
        lanes.store(done + x, m, quads + x);
    }
}
#endif

//! The FilterHooks of a filter whose 8-bit pixels the lanes take (FILTER_GAUSSIAN,
//! FILTER_EWA), said once: Filter (deriving from this, and a friend of it)
//! offers takesLanes(), whether they do in this call, group(), its kernel of
//! up to kLanes pixels, and its texture tex_ and hand-over flag linear_.
template <typename T, int CN, class Filter>
class LaneHooks : public FilterHooks<T, CN> {
    using WT = WorkType<T>;

public:
    //! FilterHooks::filterRun: kLanes footprints at a time, and their bilinear hand-over.
    void filterRun(const Quad_<WT>* quads, const uchar* status, int n, WT* values, WT* plains, uchar* done) const {
        if constexpr (k8Bits) {
            if (self().takesLanes())
                return filterRunInLanes(self().tex_, self().linear_, quads, status, n, values, plains, done,
                                        self().group());
        }
        FilterHooks<T, CN>::filterRun(quads, status, n, values, plains, done);
    }
    //! FilterHooks::takesMatrix: where filterRun takes the pixels, on a build of more than one lane.
    bool takesMatrix() const { return k8Bits && kMatrixInLanes && self().takesLanes(); }
    //! FilterHooks::filterMatrixRun, the footprints from the matrix in the lanes (LaneQuads).
    void filterMatrixRun(const glm::dmat3& toSource, int y, Range xs, Quad_<WT>* quads, uchar* status, WT* values,
                         WT* plains, uchar* done) const {
        if constexpr (k8Bits && kMatrixInLanes)
            return filterMatrixRunInLanes(self().tex_, self().linear_, toSource, y, xs, quads, status, values, plains,
                                          done, self().group());
        FilterHooks<T, CN>::filterMatrixRun(toSource, y, xs, quads, status, values, plains, done);
    }

private:
    static constexpr bool k8Bits = std::is_same<T, uchar>::value;
    const Filter& self() const { return static_cast<const Filter&>(*this); }
};

MIPWARP_SIMD_END

#endif
