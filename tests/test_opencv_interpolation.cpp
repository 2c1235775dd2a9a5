// Where no footprint is filtered the warp is OpenCV's own: to the bit the
// linked cv::warpPerspective / cv::warpAffine wherever every footprint holds
// at most a texel, and the call's WarpPlan says so in closed form; the
// hand-over band continues OpenCV's magnified pixels under every flag.
#include "test_util.hpp"

using namespace mipwarp_test;
namespace mw = cv::mipwarp;

namespace {

//! Turns by `degrees` and scales by `scale` about the centre of a `size` image (source to destination).
cv::Matx33d turned(cv::Size size, double degrees, double scale) {
    const cv::Mat m = cv::getRotationMatrix2D(cv::Point2f((size.width - 1) / 2.f, (size.height - 1) / 2.f), degrees, scale);
    return cv::Matx33d(m.at<double>(0, 0), m.at<double>(0, 1), m.at<double>(0, 2), m.at<double>(1, 0),
                       m.at<double>(1, 1), m.at<double>(1, 2), 0, 0, 1);
}

cv::Mat rows2(const cv::Matx33d& m) { return cv::Mat(m).rowRange(0, 2).clone(); }

//! The footprint area of destination pixel (x, y) under destination-to-source H: its quad's.
double footprintArea(const cv::Matx33d& H, int x, int y) {
    cv::Point2d p[4];
    const double X[4] = {x - 0.5, x + 0.5, x + 0.5, x - 0.5}, Y[4] = {y - 0.5, y - 0.5, y + 0.5, y + 0.5};
    for (int i = 0; i < 4; ++i) {
        const cv::Vec3d h = H * cv::Vec3d(X[i], Y[i], 1);
        p[i] = cv::Point2d(h[0] / h[2], h[1] / h[2]);
    }
    const cv::Point2d a = p[2] - p[0], b = p[3] - p[1];
    return 0.5 * std::abs(a.x * b.y - a.y * b.x);
}

//! A ground plane of a 96x96 source in an 80x60 destination (destination to
//! source): the top row takes the source's 96 columns, the bottom row 25, so
//! footprints run from 7.4 texels down to 0.13, a third of them minified.
const cv::Size kPlaneSource(96, 96), kPlaneDestination(80, 60);
cv::Matx33d groundPlane() {
    const std::vector<cv::Point2f> srcQuad = {{0, 0}, {95, 0}, {60, 95}, {35, 95}};
    const std::vector<cv::Point2f> dstQuad = {{0, 0}, {79, 0}, {79, 59}, {0, 59}};
    return cv::Matx33d(cv::getPerspectiveTransform(dstQuad, srcQuad));
}

const int kFlags[] = {cv::INTER_LINEAR, cv::INTER_CUBIC, cv::INTER_LANCZOS4};
const int kBorders[] = {cv::BORDER_CONSTANT, cv::BORDER_REPLICATE, cv::BORDER_REFLECT, cv::BORDER_REFLECT_101,
                        cv::BORDER_WRAP};

} // namespace

TEST(OpenCVInterpolation, MagnifyingCallsAreOpenCVsWarpToTheBit) {
    const cv::Size size(37, 29);
    for (const int type : {CV_8UC1, CV_8UC3, CV_16UC4, CV_16SC2, CV_8UC(6)})
        for (const int flags : kFlags) {
            if (CV_MAT_CN(type) > 4 && flags != cv::INTER_LINEAR) continue; // OpenCV refuses them
            const cv::Mat src = randomImage(size, type, 7);
            for (const int border : kBorders) {
                // A turn at 1:1, a 2.3x magnification, a mild perspective that magnifies everywhere.
                const cv::Matx33d M[] = {turned(size, 33, 1.0), turned(size, -71, 2.3),
                                         cv::Matx33d(1.6, 0.1, 3, -0.05, 1.5, 2, 0.002, 0.001, 1)};
                for (const cv::Matx33d& m : M) {
                    for (const bool affine : {true, false}) {
                        if (affine && (m(2, 0) != 0 || m(2, 1) != 0)) continue;
                        cv::Mat ours, theirs;
                        const cv::Scalar value(3, 100, 250, 7);
                        if (affine) {
                            mw::warpAffine(src, ours, rows2(m), size, flags, border, value);
                            cv::warpAffine(src, theirs, rows2(m), size, flags, border, value);
                        } else {
                            mw::warpPerspective(src, ours, m, size, flags, border, value);
                            cv::warpPerspective(src, theirs, m, size, flags, border, value);
                        }
                        EXPECT_TRUE(mw::WarpPlan(size, type, affine ? rows2(m) : cv::Mat(m), size, flags,
                                                          border, mw::WarpParams(), affine).byOpenCV());
                        EXPECT_EQ(maxDiff(ours, theirs), 0) << "type " << type << " flags " << flags << " border "
                                                            << border << " affine " << affine << " M " << m;
                    }
                }
            }
        }
}

TEST(OpenCVInterpolation, PlanIsOpenCVsOnlyWhereNothingIsFiltered) {
    const cv::Size size(64, 48);
    const auto says = [&](int type, const cv::Matx33d& M, int flags, int border = cv::BORDER_REPLICATE,
                          int filter = mw::FILTER_GAUSSIAN) {
        return mw::WarpPlan(size, type, cv::Mat(M), size, flags, border, withFilter(filter), false).byOpenCV();
    };
    const cv::Matx33d turn = turned(size, 20, 1.0), shrink = turned(size, 20, 0.95);
    EXPECT_TRUE(says(CV_8UC3, turn, cv::INTER_LINEAR));
    EXPECT_FALSE(says(CV_8UC3, shrink, cv::INTER_LINEAR)); // the hand-over band filters
    EXPECT_TRUE(says(CV_32FC1, shrink, cv::INTER_NEAREST)); // nearest is cv2's copy in every case
    EXPECT_FALSE(says(CV_32FC1, turn, cv::INTER_LINEAR));   // OpenCV 4.6 moves float constants by an ulp
    EXPECT_FALSE(says(CV_64FC1, turn, cv::INTER_LINEAR));
    EXPECT_FALSE(says(CV_8UC3, turn, cv::INTER_LINEAR, cv::BORDER_TRANSPARENT));
    EXPECT_FALSE(says(CV_8UC(5), turn, cv::INTER_CUBIC)); // OpenCV refuses cubic beyond 4 channels
    EXPECT_TRUE(says(CV_8UC(5), turn, cv::INTER_LINEAR));
    // FILTER_TRILINEAR decides by its Jacobian, and under affine maps only.
    EXPECT_TRUE(mw::WarpPlan(size, CV_8UC1, rows2(turn), size, cv::INTER_LINEAR, cv::BORDER_REPLICATE,
                                      withFilter(mw::FILTER_TRILINEAR), true).byOpenCV());
    EXPECT_FALSE(says(CV_8UC1, turn, cv::INTER_LINEAR, cv::BORDER_REPLICATE, mw::FILTER_TRILINEAR));
    // A ground plane: near rows magnified, far rows shrunk.
    EXPECT_FALSE(says(CV_8UC1, groundPlane(size, 10, 15, 50), cv::INTER_LINEAR));
    // Periodic borders: only where OpenCV's short coordinates reach every point.
    const cv::Matx33d far = cv::Matx33d(1, 0, 40000, 0, 1, 0, 0, 0, 1) * turn;
    EXPECT_TRUE(says(CV_8UC1, far, cv::INTER_LINEAR, cv::BORDER_CONSTANT));
    EXPECT_FALSE(says(CV_8UC1, far, cv::INTER_LINEAR, cv::BORDER_WRAP));
}

namespace {

//! Warps 8-bit `src` by destination-to-source `toSource` with every flag:
//! the magnified pixels must be OpenCV's to the bit, the minified ones the
//! filter's (the float path's, which has no OpenCV part, within a grey level)
//! beyond the hand-over band, whose partner is OpenCV's interpolation under
//! every flag (BandUnderCubicBlendsTheFilterWithOpenCVs).
//! Counts the pixels checked of each kind.
void expectOpenCVsWhereMagnifiedAndFilteredElsewhere(const cv::Mat& src, const cv::Matx33d& toSource, cv::Size dsize,
                                                     int border, int& magnified, int& filtered) {
    cv::Mat srcFloat;
    src.convertTo(srcFloat, CV_32F);
    for (const int flags : kFlags) {
        cv::Mat ours, theirs, floatPath;
        const int inverse = flags | cv::WARP_INVERSE_MAP;
        mw::warpPerspective(src, ours, toSource, dsize, inverse, border);
        cv::warpPerspective(src, theirs, toSource, dsize, inverse, border);
        mw::warpPerspective(srcFloat, floatPath, toSource, dsize, inverse, border);
        floatPath.convertTo(floatPath, CV_8U);
        for (int y = 0; y < dsize.height; ++y)
            for (int x = 0; x < dsize.width; ++x) {
                const double area = footprintArea(toSource, x, y);
                const cv::Vec3b o = ours.at<cv::Vec3b>(y, x);
                if (area <= 0.999) {
                    ++magnified;
                    ASSERT_EQ(o, theirs.at<cv::Vec3b>(y, x)) << "magnified pixel " << x << "," << y;
                } else if (area > 1.001 * 1.5625) {
                    ++filtered;
                    ASSERT_LE(cv::norm(cv::Vec3d(o) - cv::Vec3d(floatPath.at<cv::Vec3b>(y, x)), cv::NORM_INF), 1)
                        << "filtered pixel " << x << "," << y << " flags " << flags;
                }
            }
    }
}

} // namespace

TEST(OpenCVInterpolation, PartlyMagnifyingHomographyIsOpenCVsWhereMagnifiedAndFilteredElsewhere) {
    int magnified = 0, filtered = 0;
    expectOpenCVsWhereMagnifiedAndFilteredElsewhere(randomImage(kPlaneSource, CV_8UC3, 3), groundPlane(),
                                                    kPlaneDestination, cv::BORDER_REFLECT_101, magnified, filtered);
    EXPECT_EQ(magnified, 3 * 3200);
    EXPECT_EQ(filtered, 3 * 1200); // beyond the band
}

TEST(OpenCVInterpolation, MinifiedCornerAmongMagnifiedRowsIsFiltered) {
    // A cell of albumentations' GridElasticDeform: the top-left corner shrinks
    // the source 1.4x, the rest magnifies. The rows' magnified runs span the
    // whole destination between them, though the corner's pixels are not
    // among them: the call is not OpenCV's whole (it was, and the uint8 image
    // came out aliased where float32 was filtered).
    const cv::Size size(99, 101);
    const cv::Matx33d toDestination(0.7307692307692308, 0, 0, 0, 0.6538461538461539, 0, -0.02692307692307692,
                                    -0.03461538461538462, 1);
    const cv::Matx33d toSource = toDestination.inv();
    EXPECT_FALSE(mw::WarpPlan(size, CV_8UC3, cv::Mat(toDestination), size, cv::INTER_LINEAR).byOpenCV());
    int magnified = 0, filtered = 0;
    expectOpenCVsWhereMagnifiedAndFilteredElsewhere(randomImage(size, CV_8UC3, 4), toSource, size,
                                                    cv::BORDER_CONSTANT, magnified, filtered);
    EXPECT_EQ(filtered, 3 * 5) << magnified; // 5 of the corner's 27 pixels lie beyond the band
    EXPECT_GT(magnified, 3 * 9000);
}

namespace {

//! OpenCV's cubic interpolation (A = -0.75) of channel c of 8-bit `src` at
//! the exact point (x, y) under BORDER_REPLICATE, in double.
double cubicAt(const cv::Mat& src, double x, double y, int c) {
    const auto weights = [](double t, double* k) {
        constexpr double A = -0.75;
        k[0] = ((A * (t + 1) - 5 * A) * (t + 1) + 8 * A) * (t + 1) - 4 * A;
        k[1] = ((A + 2) * t - (A + 3)) * t * t + 1;
        k[2] = ((A + 2) * (1 - t) - (A + 3)) * (1 - t) * (1 - t) + 1;
        k[3] = 1 - k[0] - k[1] - k[2];
    };
    const int x0 = (int)std::floor(x), y0 = (int)std::floor(y);
    double kx[4], ky[4];
    weights(x - x0, kx);
    weights(y - y0, ky);
    double sum = 0;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
            const int u = std::clamp(x0 - 1 + i, 0, src.cols - 1), v = std::clamp(y0 - 1 + j, 0, src.rows - 1);
            sum += ky[j] * kx[i] * src.ptr<uchar>(v)[u * src.channels() + c];
        }
    return sum;
}

} // namespace

TEST(OpenCVInterpolation, BandUnderCubicBlendsTheFilterWithOpenCVs) {
    // A 0.9 shrink: every footprint holds 1.23 texels, in the hand-over band,
    // where a pixel is t F + (1 - t) P, t = (1 / 0.9 - 1) / 0.25. Under
    // INTER_CUBIC the partner P of an 8-bit image is OpenCV's interpolation
    // (its warp, on its 1/32-texel grid), where the float path's is mipwarp's
    // own at the exact point; the filter F is the same. So the 8-bit pixel is
    // the float path's moved by (1 - t) (OpenCV's - the exact cubic).
    const cv::Size size(64, 64), dsize(56, 56);
    const cv::Mat src = randomImage(size, CV_8UC3, 11);
    cv::Mat srcFloat;
    src.convertTo(srcFloat, CV_32F);
    const cv::Matx33d toSource = turned(dsize, 0, 0.9).inv() * cv::Matx33d(1, 0, 4, 0, 1, 4, 0, 0, 1).inv();
    const int flags = cv::INTER_CUBIC | cv::WARP_INVERSE_MAP;
    cv::Mat ours, theirs, floatPath;
    mw::warpPerspective(src, ours, toSource, dsize, flags, cv::BORDER_REPLICATE);
    cv::warpPerspective(src, theirs, toSource, dsize, flags, cv::BORDER_REPLICATE);
    mw::warpPerspective(srcFloat, floatPath, toSource, dsize, flags, cv::BORDER_REPLICATE);
    const double t = (1 / 0.9 - 1) / 0.25;
    double worst = 0, moved = 0;
    for (int y = 0; y < dsize.height; ++y)
        for (int x = 0; x < dsize.width; ++x) {
            const cv::Vec3d p = toSource * cv::Vec3d(x, y, 1);
            for (int c = 0; c < 3; ++c) {
                const double openCVs = theirs.at<cv::Vec3b>(y, x)[c], exact = cubicAt(src, p[0] / p[2], p[1] / p[2], c);
                const double expected = floatPath.at<cv::Vec3f>(y, x)[c] + (1 - t) * (openCVs - exact);
                worst = std::max(worst, std::abs(ours.at<cv::Vec3b>(y, x)[c] - std::clamp(expected, 0.0, 255.0)));
                moved = std::max(moved, std::abs(openCVs - exact));
            }
        }
    EXPECT_LE(worst, 1.0);
    EXPECT_GT(moved, 3.0); // the grid moves noise's cubic by several levels: the test tells the partners apart
}

TEST(OpenCVInterpolation, WholeCallLeavesADestinationThatSharesTheSource) {
    const cv::Mat src = randomImage(cv::Size(40, 30), CV_8UC3, 5);
    const cv::Matx33d turn = turned(src.size(), 90, 1.0);
    cv::Mat expected, inPlace = src.clone();
    cv::warpPerspective(src, expected, turn, src.size());
    mw::warpPerspective(inPlace, inPlace, turn, src.size());
    EXPECT_EQ(maxDiff(inPlace, expected), 0);
    // A destination that overlaps the source without being it.
    cv::Mat big(60, 40, CV_8UC3);
    src.copyTo(big.rowRange(0, 30));
    cv::Mat overlapping = big.rowRange(10, 40);
    mw::warpPerspective(big.rowRange(0, 30), overlapping, turn, src.size());
    EXPECT_EQ(maxDiff(overlapping, expected), 0);
}

TEST(OpenCVInterpolation, BandUnderLinearContinuesOpenCVsMagnifiedPixels) {
    // A ramp of shrink across one texel: w = 1 + g x, each footprint
    // holding 1.0015 / w^3 texels, from 1.0015 at the left to 0.9985 at the
    // right. Just past one texel the hand-over's t = (sqrt(area) - 1) / 0.25
    // is at most 0.002 (area <= 1.001), so a pixel there is its partner
    // within t 255 + rounding, one level: the partner must be OpenCV's own
    // interpolation, as for the magnified pixels beside it, not mipwarp's
    // exact bilinear, which OpenCV's 1/32-texel grid moves by up to
    // (|Ix| + |Iy|) / 64, several levels on noise (the seam at area 1).
    const cv::Size srcSize(220, 60), dsize(200, 40);
    const double s = std::sqrt(1.0015), g = 0.001 / 199;
    const cv::Matx33d toSource(s, 0, 5, 0, s, 5, g, 0, 1);
    const cv::Mat src = randomImage(srcSize, CV_8UC1, 21);
    const int flags = cv::INTER_LINEAR | cv::WARP_INVERSE_MAP;
    cv::Mat ours, theirs;
    mw::warpPerspective(src, ours, toSource, dsize, flags, cv::BORDER_REPLICATE);
    cv::warpPerspective(src, theirs, toSource, dsize, flags, cv::BORDER_REPLICATE);
    const auto bilinearAt = [&](double x, double y) {
        const int x0 = (int)std::floor(x), y0 = (int)std::floor(y);
        const double fx = x - x0, fy = y - y0;
        const auto at = [&](int u, int v) {
            return (double)src.at<uchar>(std::clamp(v, 0, src.rows - 1), std::clamp(u, 0, src.cols - 1));
        };
        return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
               fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
    };
    int band = 0, magnified = 0;
    double moved = 0;
    for (int y = 0; y < dsize.height; ++y)
        for (int x = 0; x < dsize.width; ++x) {
            const double area = footprintArea(toSource, x, y);
            const int o = ours.at<uchar>(y, x), t = theirs.at<uchar>(y, x);
            if (area <= 0.999) {
                ++magnified;
                ASSERT_EQ(o, t) << "magnified pixel " << x << "," << y;
            } else if (area > 1.0 && area <= 1.001) {
                ++band;
                ASSERT_LE(std::abs(o - t), 1) << "band pixel " << x << "," << y << " area " << area;
                const cv::Vec3d p = toSource * cv::Vec3d(x, y, 1);
                moved = std::max(moved, std::abs(t - bilinearAt(p[0] / p[2], p[1] / p[2])));
            }
        }
    EXPECT_GT(band, 2000);
    EXPECT_GT(magnified, 1000);
    EXPECT_GT(moved, 3.0); // the grid moves noise by several levels there: the test tells the partners apart
}

TEST(OpenCVInterpolation, PlanRunsTheFilterAroundARegionTheCallerFilled) {
    // On the ground plane the plan's region holds the magnified pixels and the
    // band: a caller that filled it with its own OpenCV's warp (here, 77
    // everywhere) finds it left where magnified, blended into in the band, and
    // the pixels beyond the band the filter's alone, as in a call of its own.
    const cv::Size srcSize = kPlaneSource, dsize = kPlaneDestination;
    const cv::Matx33d toSource = groundPlane();
    const cv::Mat src = randomImage(srcSize, CV_8UC1, 9);
    const int flags = cv::INTER_LINEAR | cv::WARP_INVERSE_MAP;
    const mw::WarpPlan plan(srcSize, src.type(), toSource, dsize, flags);
    ASSERT_EQ(plan.path(), mw::WarpPlan::PATH_FILTER);
    const cv::Rect region = plan.openCVRegion();
    ASSERT_FALSE(region.empty());
    cv::Mat linked, caller(dsize, src.type(), cv::Scalar(0));
    mw::warpPerspective(src, linked, toSource, dsize, flags);
    caller(region).setTo(77);
    mw::warpPlanned(src, caller, plan, cv::Scalar(), true);
    int magnified = 0;
    for (int y = 0; y < dsize.height; ++y)
        for (int x = 0; x < dsize.width; ++x) {
            const double area = footprintArea(toSource, x, y);
            if (area <= 0.999) {
                ++magnified;
                ASSERT_TRUE(region.contains(cv::Point(x, y)));
                ASSERT_EQ(caller.at<uchar>(y, x), 77) << x << "," << y;
            }
            if (area > 1.001 * 1.5625) {
                ASSERT_EQ(caller.at<uchar>(y, x), linked.at<uchar>(y, x)) << x << "," << y;
            }
        }
    EXPECT_EQ(magnified, 3200);
    // The region's own warp, as the plan states it, is the call's there.
    cv::Mat regionWarp;
    cv::warpPerspective(src, regionWarp, plan.openCVMatrix(), region.size(), plan.openCVFlags(), plan.borderMode());
    cv::Mat byItself;
    mw::warpPerspective(src, byItself, toSource, dsize, flags);
    int equal = 0;
    for (int y = 0; y < region.height; ++y)
        for (int x = 0; x < region.width; ++x)
            if (footprintArea(toSource, x + region.x, y + region.y) <= 0.999)
                equal += regionWarp.at<uchar>(y, x) == byItself.at<uchar>(y + region.y, x + region.x);
    EXPECT_EQ(equal, 3200);
    // A filled region needs a destination of the call's size and type.
    cv::Mat wrong;
    EXPECT_THROW(mw::warpPlanned(src, wrong, plan, cv::Scalar(), true), cv::Exception);
}

TEST(OpenCVInterpolation, NewDestinationUnderTransparentStartsAtZero) {
    // BORDER_TRANSPARENT leaves the pixels mapped outside the source: in a
    // destination made by the call they are 0, not the memory's old contents,
    // on every path (INTER_NEAREST's copy, the filter). The heap is primed
    // with freed images of 0xAB so that a missing clear shows every time.
    const cv::Mat src = randomImage(cv::Size(40, 30), CV_8UC3, 2);
    const cv::Matx33d shift(1, 0, 20, 0, 1, 0, 0, 0, 1); // the left 20 columns map outside
    for (const int flags : {cv::INTER_NEAREST, cv::INTER_LINEAR, cv::INTER_CUBIC})
        for (const bool affine : {false, true})
            for (int attempt = 0; attempt < 8; ++attempt) {
                { std::vector<cv::Mat> primed(4, cv::Mat(src.size(), src.type(), cv::Scalar::all(0xAB))); }
                for (int i = 0; i < 4; ++i) cv::Mat(src.size(), src.type(), cv::Scalar::all(0xAB)).release();
                cv::Mat out;
                if (affine) mw::warpAffine(src, out, rows2(shift), src.size(), flags, cv::BORDER_TRANSPARENT);
                else mw::warpPerspective(src, out, shift, src.size(), flags, cv::BORDER_TRANSPARENT);
                ASSERT_EQ(cv::countNonZero(out.colRange(0, 19).reshape(1)), 0) << "flags " << flags << " affine "
                                                                              << affine;
            }
}
