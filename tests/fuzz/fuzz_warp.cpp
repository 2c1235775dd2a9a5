// libFuzzer target: random homographies, remap maps, sizes, types, border
// modes, flags and filter options through the C++ API (warpPerspective,
// warpAffine, remap; on an array or a Mipmap). Built by .ci/fuzz.sh with
// -fsanitize=fuzzer,address,undefined.
//
// Half of the inputs are built to be valid (a well-conditioned map, or one in
// 8 singular or nearly so, which cv2 takes too; every argument in range, any
// depth mipwarp takes with 1 to 6 channels, BORDER_ISOLATED or not; remap's
// maps may hold NaN and Inf): they must not throw,
// must give the destination's size and type, and with a finite float source
// and a convex reconstruction (INTER_NEAREST, INTER_LINEAR) every output value
// must lie between the smallest and largest of the source, the border value
// and what BORDER_TRANSPARENT leaves. The other half are arbitrary (NaN and
// Inf in M, unknown enums, negative sizes, maps of a wrong type or size): they
// may throw a cv::Exception, nothing else.
#include <fuzzer/FuzzedDataProvider.h>
#include <opencv2/mipwarp.hpp>

#include <cstdio>
#include <iostream>
#include <cstdlib>

namespace mw = cv::mipwarp;

namespace {

[[noreturn]] void fail(const char* what) {
    std::fprintf(stderr, "fuzz_warp: %s\n", what);
    std::abort();
}

// Mostly up to 64x64; one in 16 long and thin, up to 40000 (above remap's
// 32767), about log-uniform in length since long ones are slow to fill.
cv::Size sourceSize(FuzzedDataProvider& in) {
    if (in.ConsumeIntegralInRange(0, 15) != 0) return {in.ConsumeIntegralInRange(1, 64), in.ConsumeIntegralInRange(1, 64)};
    const int octave = in.ConsumeIntegralInRange(6, 15);
    const int length = in.ConsumeIntegralInRange(1 << (octave - 1), std::min(40000, 1 << octave));
    return in.ConsumeBool() ? cv::Size(1, length) : cv::Size(length, 1);
}

cv::Mat source(FuzzedDataProvider& in, bool valid) {
    static const int kValidDepths[] = {CV_8U, CV_16U, CV_16S, CV_32F, CV_64F};
    static const int kAnyDepths[] = {CV_8U, CV_8S, CV_16U, CV_16S, CV_32S, CV_32F, CV_64F, CV_16F};
    const int depth = valid ? in.PickValueInArray(kValidDepths) : in.PickValueInArray(kAnyDepths);
    const int cn = in.ConsumeIntegralInRange(1, 6);
    const cv::Size size = sourceSize(in);
    cv::Mat m(size.height, size.width * cn, CV_MAKETYPE(depth, 1));
    cv::RNG rng(in.ConsumeIntegral<uint64_t>());
    rng.fill(m, cv::RNG::UNIFORM, 0, depth == CV_8U ? 256 : 1000);
    // Invalid inputs may hold NaN and Inf texels too.
    if (!valid && (depth == CV_32F || depth == CV_64F) && in.ConsumeBool()) {
        const double special = in.PickValueInArray({NAN, INFINITY, -INFINITY});
        const int i = in.ConsumeIntegralInRange<int>(0, (int)m.total() - 1);
        if (depth == CV_32F) m.at<float>(i / m.cols, i % m.cols) = (float)special;
        else m.at<double>(i / m.cols, i % m.cols) = special;
    }
    return m.reshape(cn);
}

// A homography from bounded parameters: scale exp(+-8) per axis, rotation,
// shear, translation and a perspective row; rejected later if ill-conditioned.
cv::Matx33d structuredMatrix(FuzzedDataProvider& in) {
    const double sx = std::exp(in.ConsumeFloatingPointInRange(-8.0, 8.0));
    const double sy = std::exp(in.ConsumeFloatingPointInRange(-8.0, 8.0));
    const double a = in.ConsumeFloatingPointInRange(-CV_PI, CV_PI), k = in.ConsumeFloatingPointInRange(-2.0, 2.0);
    const double tx = in.ConsumeFloatingPointInRange(-1e4, 1e4), ty = in.ConsumeFloatingPointInRange(-1e4, 1e4);
    const double px = in.ConsumeFloatingPointInRange(-0.2, 0.2), py = in.ConsumeFloatingPointInRange(-0.2, 0.2);
    const cv::Matx33d R(std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1);
    return cv::Matx33d(sx, k * sx, tx, 0, sy, ty, px, py, 1) * R;
}

cv::Mat anyMatrix(FuzzedDataProvider& in, int rows) {
    cv::Mat m(rows, 3, in.ConsumeBool() ? CV_64F : CV_32F);
    for (int i = 0; i < rows * 3; ++i) {
        const double v = in.ConsumeBool() ? in.ConsumeFloatingPoint<double>()
                                          : in.ConsumeFloatingPointInRange(-4.0, 4.0);
        if (m.depth() == CV_32F) m.at<float>(i / 3, i % 3) = (float)v;
        else m.at<double>(i / 3, i % 3) = v;
    }
    return m;
}

bool wellConditioned(const cv::Matx33d& m) {
    cv::Matx33d inverse;
    return cv::invert(m, inverse, cv::DECOMP_SVD) > 1e-10;
}

// Inside [lo, hi] up to float rounding.
bool inRange(const cv::Mat& dst, double lo, double hi) {
    const double slack = 1e-4 * (hi - lo) + 1e-3;
    return cv::checkRange(dst, true, nullptr, lo - slack, hi + slack);
}

// remap's maps: the points H (x, y) of a dsize grid, some replaced by NaN, Inf
// or far points (which remap must treat as pixels that map to infinity), in
// one of the formats cv::remap takes; arbitrary inputs may also get a wrong
// type or a map2 of the wrong size.
void remapMaps(FuzzedDataProvider& in, const cv::Matx33d& H, cv::Size dsize, bool valid, cv::Mat& map1,
               cv::Mat& map2) {
    static const float kSpecial[] = {NAN, INFINITY, -INFINITY, 1e30f, -1e30f, 4.2e6f, -0.5f};
    cv::Mat points(dsize, CV_32FC2);
    cv::RNG rng(in.ConsumeIntegral<uint64_t>());
    const int specialOneIn = in.ConsumeIntegralInRange(2, 1000);
    for (int y = 0; y < dsize.height; ++y)
        for (int x = 0; x < dsize.width; ++x) {
            const cv::Vec3d h = H * cv::Vec3d(x, y, 1);
            cv::Vec2f& p = points.at<cv::Vec2f>(y, x);
            p = cv::Vec2f((float)(h[0] / h[2]), (float)(h[1] / h[2]));
            if (rng.uniform(0, specialOneIn) == 0) p[rng.uniform(0, 2)] = kSpecial[rng.uniform(0, 7)];
        }
    switch (in.ConsumeIntegralInRange(0, valid ? 2 : 4)) {
    case 0: map1 = points; break;
    case 1: {
        cv::Mat xy[2];
        cv::split(points, xy);
        map1 = xy[0], map2 = xy[1];
        break;
    }
    case 2: cv::convertMaps(points, cv::noArray(), map1, map2, CV_16SC2); break;
    case 3: points.convertTo(map1, CV_64F); break;
    default: map1 = points, map2 = cv::Mat(dsize.height + 1, dsize.width, CV_32FC1, cv::Scalar(0)); break;
    }
}

void runOne(FuzzedDataProvider& in) {
    const bool valid = in.ConsumeBool();
    const cv::Mat src = source(in, valid);
    enum Kind { PERSPECTIVE, AFFINE, REMAP };
    const Kind kind = (Kind)in.ConsumeIntegralInRange(0, 2);
    const int rows = kind == AFFINE ? 2 : 3;

    cv::Mat M;
    const cv::Matx33d H = structuredMatrix(in);
    if (valid && in.ConsumeIntegralInRange(0, 7) == 0) {
        // Singular or nearly so, as cv2 takes it: a row or the whole matrix
        // scaled towards zero, or two rows made parallel.
        cv::Matx33d S = H;
        const int r = in.ConsumeIntegralInRange(0, rows - 1);
        const double t = in.PickValueInArray({0.0, 1e-15, 1e-8});
        for (int c = 0; c < 3; ++c) S(r, c) = in.ConsumeBool() ? t * S(r, c) : t * S(r, c) + S((r + 1) % rows, c);
        if (in.ConsumeBool()) S = S * t;
        M = cv::Mat(S).rowRange(0, rows).clone();
    } else if (valid) {
        if (!wellConditioned(H)) return;
        M = cv::Mat(H).rowRange(0, rows).clone();
        if (kind == AFFINE &&
            !wellConditioned(cv::Matx33d(H(0, 0), H(0, 1), H(0, 2), H(1, 0), H(1, 1), H(1, 2), 0, 0, 1)))
            return;
    } else {
        M = anyMatrix(in, in.ConsumeBool() ? rows : in.ConsumeIntegralInRange(1, 4));
    }

    static const int kInterpolations[] = {cv::INTER_NEAREST, cv::INTER_LINEAR, cv::INTER_CUBIC, cv::INTER_AREA,
                                          cv::INTER_LANCZOS4, cv::INTER_LINEAR_EXACT, cv::INTER_NEAREST_EXACT};
    int flags = valid ? in.PickValueInArray(kInterpolations) : in.ConsumeIntegralInRange(-1, 7);
    // remap takes an interpolation alone.
    if (in.ConsumeBool() && (kind != REMAP || !valid)) flags |= cv::WARP_INVERSE_MAP;
    if (!valid && in.ConsumeBool()) flags |= 1 << in.ConsumeIntegralInRange(0, 30);

    static const int kBorders[] = {cv::BORDER_CONSTANT,    cv::BORDER_REPLICATE, cv::BORDER_REFLECT,
                                   cv::BORDER_REFLECT_101, cv::BORDER_WRAP,      cv::BORDER_TRANSPARENT};
    const int border = (valid ? in.PickValueInArray(kBorders) : in.ConsumeIntegralInRange(-1, 17)) |
                       (in.ConsumeBool() ? cv::BORDER_ISOLATED : 0);
    const cv::Scalar borderValue = cv::Scalar::all(in.ConsumeFloatingPointInRange(0.0, 300.0));

    mw::WarpParams p;
    p.filter = valid ? in.ConsumeIntegralInRange(0, 2) : in.ConsumeIntegralInRange(-1, 3);
    // About log-uniform in [1, 1024]: a large budget costs that many reads per pixel.
    const int octave = 1 << in.ConsumeIntegralInRange(0, 10);
    p.texels = valid ? in.ConsumeIntegralInRange(std::max(1, octave / 2), octave) : in.ConsumeIntegralInRange(-2, 1030);
    p.alpha = valid ? in.ConsumeFloatingPointInRange(0.0f, 32.0f) : in.ConsumeFloatingPoint<float>();
    p.lod = valid ? in.ConsumeIntegralInRange(0, 1) : in.ConsumeIntegralInRange(-1, 2);

    // dsize (0, 0) means the source's size, so only small sources may ask for it.
    cv::Size dsize(in.ConsumeIntegralInRange(valid ? 1 : -2, 64), in.ConsumeIntegralInRange(valid ? 1 : -2, 64));
    if (in.ConsumeIntegralInRange(0, 15) == 0) dsize = in.ConsumeBool() ? cv::Size(1, 4096) : cv::Size(4096, 1);
    if (kind == REMAP) dsize = cv::Size(std::max(dsize.width, 0), std::max(dsize.height, 0));
    else if (in.ConsumeIntegralInRange(0, 7) == 0 && src.total() <= 4096) dsize = cv::Size();
    const cv::Size expectedSize = dsize == cv::Size() ? src.size() : dsize;
    cv::Mat map1, map2;
    if (kind == REMAP) remapMaps(in, H, dsize, valid, map1, map2);

    const double untouched = in.ConsumeFloatingPointInRange(0.0, 300.0); // what BORDER_TRANSPARENT leaves
    cv::Mat dst;
    if (valid && (border & ~cv::BORDER_ISOLATED) == cv::BORDER_TRANSPARENT)
        dst = cv::Mat(expectedSize.height, expectedSize.width * src.channels(), src.depth(), cv::Scalar(untouched))
                  .reshape(src.channels());
    const bool usePyramid = in.ConsumeBool();
    if (std::getenv("FUZZ_WARP_PRINT")) // to read what a saved input asks for
        std::cerr << (valid ? "valid" : "arbitrary") << " kind " << kind << " src " << src.size() << " type "
                  << src.type() << " dsize " << dsize << " flags " << flags << " border " << border << " filter "
                  << p.filter << " texels " << p.texels << " alpha " << p.alpha << " lod " << p.lod << " pyramid "
                  << usePyramid << "\nM = " << M << "\n";
    try {
        const auto call = [&](const auto& from) {
            switch (kind) {
            case PERSPECTIVE: return mw::warpPerspective(from, dst, M, dsize, flags, border, borderValue, p);
            case AFFINE: return mw::warpAffine(from, dst, M, dsize, flags, border, borderValue, p);
            default: return mw::remap(from, dst, map1, map2, flags, border, borderValue, p);
            }
        };
        if (usePyramid) call(mw::Mipmap(src));
        else call(src);
    } catch (const cv::Exception& e) {
        if (valid) {
            std::fprintf(stderr, "%s\n", e.what());
            fail("a valid call threw");
        }
        return;
    }
    if (!valid) return;
    if (dst.size() != expectedSize || dst.type() != src.type()) fail("wrong destination size or type");
    const int interpolation = flags & cv::INTER_MAX;
    const bool convex = interpolation == cv::INTER_NEAREST || interpolation == cv::INTER_LINEAR ||
                        interpolation == cv::INTER_AREA || interpolation == cv::INTER_LINEAR_EXACT ||
                        interpolation == cv::INTER_NEAREST_EXACT;
    if (src.depth() >= CV_32F) {
        double lo, hi;
        cv::minMaxLoc(src.reshape(1), &lo, &hi);
        lo = std::min({lo, borderValue[0], untouched});
        hi = std::max({hi, borderValue[0], untouched});
        if (convex ? !inRange(dst, lo, hi) : !cv::checkRange(dst)) fail("output out of range or not finite");
    }
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    // One thread: libFuzzer's coverage and timing see the whole call, and the
    // thread count does not change the output (tested in test_reliability.cpp).
    cv::setNumThreads(1);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    FuzzedDataProvider in(data, size);
    runOne(in);
    return 0;
}
