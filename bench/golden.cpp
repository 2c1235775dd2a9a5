// mipwarp_golden: a fixed corpus of warps, each output hashed, compared with
// (or written to) a committed record, so that a refactoring proves it changed
// no bit of any output.
//
//   mipwarp_golden --check bench/golden/hashes.txt   exit 1 and name every case that differs
//   mipwarp_golden --check FILE --only AVX2          one kernels' build alone (or "nearest"), as CTest
//                                                    runs each (exit 77 where this CPU does not run it)
//   mipwarp_golden --write bench/golden/hashes.txt   record this machine's paths' hashes
//   mipwarp_golden --list                             every case and its hash on every path, to stdout
//
// A path names the code that computed a case: the kernels' build
// (kernels-<build>), or INTER_NEAREST's cv2 block width, which follows the
// CPU (nearest8, nearest16). Each run takes every kernels' build this CPU runs
// (or the one MIPWARP_KERNELS picks) and the CPU's nearest path: --check
// compares those and says which recorded paths it skipped; --write replaces
// their hashes, gives a path it does not run the new hashes of its twin (a
// run path whose hash it equalled on every case of the record: AVX3 has
// equalled AVX2 on every case so far), and keeps the other paths'. A build that may reorder float sums
// (a wider one) records its own hashes where they differ from the reference
// build's (golden_record.hpp).
#include <opencv2/mipwarp.hpp>

#include <opencv2/core/utility.hpp>

#include "golden_record.hpp"
#include "kernel_builds.hpp" // the kernels' builds this CPU runs

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace mw = cv::mipwarp;
using mipwarp_golden::GoldenRecord;

namespace {

//! Every NaN of a float image as one NaN: IEEE 754 leaves the sign and payload
//! of a NaN result open, and they follow the order in which the compiler puts
//! the operands of an addition or a product.
void canonicalNaNs(cv::Mat& m) {
    if (m.depth() == CV_32F) {
        for (int y = 0; y < m.rows; ++y)
            for (float* p = m.ptr<float>(y); p < m.ptr<float>(y) + m.cols * m.channels(); ++p)
                if (std::isnan(*p)) *p = std::numeric_limits<float>::quiet_NaN();
    } else if (m.depth() == CV_64F) {
        for (int y = 0; y < m.rows; ++y)
            for (double* p = m.ptr<double>(y); p < m.ptr<double>(y) + m.cols * m.channels(); ++p)
                if (std::isnan(*p)) *p = std::numeric_limits<double>::quiet_NaN();
    }
}

//! FNV-1a over the type, the size and the pixels' bytes, NaNs canonical.
uint64_t hashOf(cv::Mat m) {
    canonicalNaNs(m);
    uint64_t h = 1469598103934665603ull;
    const auto add = [&](const void* p, size_t n) {
        for (size_t i = 0; i < n; ++i) h = (h ^ ((const uint8_t*)p)[i]) * 1099511628211ull;
    };
    const int header[3] = {m.type(), m.rows, m.cols};
    add(header, sizeof header);
    for (int y = 0; y < m.rows; ++y) add(m.ptr(y), m.cols * m.elemSize());
    return h;
}

//! A seeded noise image, with a smooth ramp under it so that filters differ from noise means.
cv::Mat source(cv::Size size, int type, uint64_t seed) {
    cv::Mat noise(size, CV_MAKETYPE(CV_64F, CV_MAT_CN(type)));
    cv::RNG rng(seed);
    rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
    const int depth = CV_MAT_DEPTH(type);
    const double scale = depth == CV_8U ? 255 : depth == CV_16U ? 65535 : depth == CV_16S ? 60000 : 1;
    const double offset = depth == CV_16S ? -30000 : 0;
    cv::Mat out;
    noise.convertTo(out, type, scale, offset);
    return out;
}

const char* depthName(int depth) {
    switch (depth) {
    case CV_8U: return "8U";
    case CV_16U: return "16U";
    case CV_16S: return "16S";
    case CV_32F: return "32F";
    default: return "64F";
    }
}

std::string typeName(int type) { return std::string(depthName(CV_MAT_DEPTH(type))) + "C" + std::to_string(CV_MAT_CN(type)); }

//! Destination-to-source homographies (used with WARP_INVERSE_MAP unless a case says otherwise).
struct Geometry {
    const char* name;
    cv::Matx33d H;
};

cv::Matx33d quadTo(cv::Size dst, std::vector<cv::Point2f> src) {
    const float W = dst.width - 0.5f, H = dst.height - 0.5f;
    const std::vector<cv::Point2f> d = {{-0.5f, -0.5f}, {W, -0.5f}, {W, H}, {-0.5f, H}};
    return cv::Matx33d(cv::getPerspectiveTransform(d, src));
}

const cv::Size kSrc(96, 80), kDst(64, 48);

std::vector<Geometry> geometries() {
    return {
        // a ground plane, 1.5 to 12 texels per pixel, partly outside the source
        {"plane", quadTo(kDst, {{-10, 2}, {105, 2}, {70, 79}, {20, 79}})},
        // inside the source: the row kernels' interior runs
        {"inside", quadTo(kDst, {{6, 5}, {90, 8}, {85, 74}, {10, 70}})},
        // a rotation and a 3.3x shrink, beyond every edge
        {"affine", cv::Matx33d(3.0 * std::cos(0.4), -3.0 * std::sin(0.4), 10, 3.0 * std::sin(0.4), 3.0 * std::cos(0.4),
                               -40, 0, 0, 1)},
        // 1.1x: the hand-over between interpolation and filtering
        {"handover", cv::Matx33d(1.1, 0.02, 3.3, -0.03, 1.12, 2.7, 0.0001, 0.0002, 1)},
        // 2.6x magnification, edges included
        {"magnify", cv::Matx33d(0.38, 0.05, -4.2, -0.04, 0.39, 30.5, 0.0005, -0.0003, 1)},
        // the line at infinity across the destination
        {"horizon", cv::Matx33d(1, 0.2, 0, 0.1, 1, 0, 0.002, 0.03, -0.6)},
        // a footprint larger than the texture: the strided scan and the budget
        {"huge", cv::Matx33d(40, 3, -900, -2, 45, -700, 0, 0, 1)},
    };
}

struct Filter {
    const char* name;
    mw::WarpParams params;
};

std::vector<Filter> filters() {
    const auto make = [](int filter, int lod, float alpha, int texels) {
        mw::WarpParams p;
        p.filter = filter, p.lod = lod, p.alpha = alpha, p.texels = texels;
        return p;
    };
    return {
        {"gauss", make(mw::FILTER_GAUSSIAN, mw::LOD_AREA, 0, 32)},
        {"gauss-a2-M8", make(mw::FILTER_GAUSSIAN, mw::LOD_AREA, 2, 8)},
        {"gauss-M1", make(mw::FILTER_GAUSSIAN, mw::LOD_AREA, 0, 1)},
        {"paper", make(mw::FILTER_GAUSSIAN, mw::LOD_PAPER, 0, 32)},
        {"paper-a2-M128", make(mw::FILTER_GAUSSIAN, mw::LOD_PAPER, 2, 128)},
        {"trilinear", make(mw::FILTER_TRILINEAR, mw::LOD_AREA, 0, 32)},
        {"ewa", make(mw::FILTER_EWA, mw::LOD_AREA, 0, 32)},
    };
}

const std::vector<std::pair<const char*, int>> kBorders = {
    {"constant", cv::BORDER_CONSTANT},       {"replicate", cv::BORDER_REPLICATE},
    {"reflect", cv::BORDER_REFLECT},         {"reflect101", cv::BORDER_REFLECT_101},
    {"wrap", cv::BORDER_WRAP},               {"transparent", cv::BORDER_TRANSPARENT},
    {"isolated", cv::BORDER_REFLECT | cv::BORDER_ISOLATED}};

const std::vector<std::pair<const char*, int>> kInterpolations = {{"nearest", cv::INTER_NEAREST},
                                                                  {"linear", cv::INTER_LINEAR},
                                                                  {"cubic", cv::INTER_CUBIC},
                                                                  {"lanczos", cv::INTER_LANCZOS4},
                                                                  {"area", cv::INTER_AREA}};

const int kTypes[] = {CV_8UC1, CV_8UC2, CV_8UC3, CV_8UC4, CV_8UC(6), CV_16UC1, CV_16UC3, CV_16SC1, CV_16SC4,
                      CV_32FC1, CV_32FC3, CV_32FC4, CV_32FC(6), CV_64FC1, CV_64FC3};

//! A destination for BORDER_TRANSPARENT to leave pixels of.
cv::Mat background(int type) { return source(kDst, type, 7); }

//! The cases, each a name and the warp that produces its output.
struct Corpus {
    std::vector<std::pair<std::string, std::function<cv::Mat()>>> cases;
    void add(std::string name, std::function<cv::Mat()> run) { cases.emplace_back(std::move(name), std::move(run)); }
};

void addWarps(Corpus& corpus) {
    const cv::Scalar value(17, 200, 3000, -1);
    // Every type under every filter and geometry (INTER_LINEAR, BORDER_REFLECT_101,
    // the Mat overload).
    for (const int type : kTypes)
        for (const Filter& f : filters())
            for (const Geometry& g : geometries()) {
                const std::string name = "perspective/" + typeName(type) + "/" + f.name + "/" + g.name;
                const mw::WarpParams p = f.params;
                const cv::Matx33d H = g.H;
                corpus.add(name, [=] {
                    cv::Mat dst;
                    mw::warpPerspective(source(kSrc, type, type), dst, H, kDst,
                                        cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REFLECT_101, value, p);
                    return dst;
                });
            }
    // Every border mode and interpolation under every filter, on the
    // geometries that cross the edges, for a few types.
    for (const int type : {CV_8UC1, CV_8UC3, CV_16SC1, CV_32FC1, CV_64FC3})
        for (const auto& border : kBorders)
            for (const auto& interp : kInterpolations)
                for (const Filter& f : filters())
                    for (const char* gname : {"plane", "magnify", "horizon", "handover"}) {
                        cv::Matx33d H;
                        for (const Geometry& g : geometries())
                            if (std::string(g.name) == gname) H = g.H;
                        const std::string name = "borders/" + typeName(type) + "/" + border.first + "/" +
                                                 interp.first + "/" + f.name + "/" + gname;
                        const mw::WarpParams p = f.params;
                        const int mode = border.second, flags = interp.second | cv::WARP_INVERSE_MAP;
                        corpus.add(name, [=] {
                            cv::Mat dst = background(type);
                            mw::warpPerspective(source(kSrc, type, type), dst, H, kDst, flags, mode, value, p);
                            return dst;
                        });
                    }
}

void addOverloads(Corpus& corpus) {
    const cv::Matx23d A(0.31, 0.05, 20.5, -0.06, 0.29, 15.2); // source to destination: a 3.3x shrink
    const cv::Matx33d Hf(0.31, 0.05, 20.5, -0.06, 0.29, 15.2, 0.0004, 0.0011, 1); // source to destination
    for (const int type : {CV_8UC1, CV_8UC3, CV_16UC4, CV_16SC3, CV_32FC1, CV_32FC(6), CV_64FC1, CV_64FC4})
        for (const auto& interp : kInterpolations)
            for (const Filter& f : filters()) {
                const std::string tail = typeName(type) + "/" + interp.first + "/" + f.name;
                const mw::WarpParams p = f.params;
                const int flags = interp.second;
                corpus.add("affine/" + tail, [=] {
                    cv::Mat dst;
                    mw::warpAffine(source(kSrc, type, 1), dst, A, kDst, flags, cv::BORDER_CONSTANT, cv::Scalar(9), p);
                    return dst;
                });
                corpus.add("affine-mipmap/" + tail, [=] {
                    cv::Mat dst;
                    mw::warpAffine(mw::Mipmap(source(kSrc, type, 1)), dst, A, kDst, flags, cv::BORDER_WRAP,
                                   cv::Scalar(), p);
                    return dst;
                });
                corpus.add("perspective-forward/" + tail, [=] {
                    cv::Mat dst;
                    mw::warpPerspective(source(kSrc, type, 2), dst, Hf, kDst, flags, cv::BORDER_REPLICATE,
                                        cv::Scalar(), p);
                    return dst;
                });
                corpus.add("perspective-mipmap/" + tail, [=] {
                    cv::Mat dst;
                    mw::warpPerspective(mw::Mipmap(source(kSrc, type, 2)), dst, cv::Mat(Hf, false), kDst, flags,
                                        cv::BORDER_CONSTANT, cv::Scalar(1, 2, 3, 4), p);
                    return dst;
                });
                corpus.add("perspective-float-M/" + tail, [=] {
                    cv::Mat dst, M;
                    cv::Mat(Hf).convertTo(M, CV_32F);
                    mw::warpPerspective(source(kSrc, type, 2), dst, M, cv::Size(), flags, cv::BORDER_REFLECT,
                                        cv::Scalar(), p);
                    return dst;
                });
                // A pyramid made elsewhere: every level a blur of the one below, not its mean.
                corpus.add("from-levels/" + tail, [=] {
                    std::vector<cv::Mat> levels = {source(kSrc, type, 3)};
                    while (levels.back().size() != cv::Size(1, 1)) {
                        cv::Mat next;
                        const cv::Mat& last = levels.back();
                        cv::resize(last, next, cv::Size((last.cols + 1) / 2, (last.rows + 1) / 2), 0, 0,
                                   cv::INTER_LINEAR);
                        levels.push_back(next);
                    }
                    cv::Mat dst;
                    mw::warpPerspective(mw::Mipmap::fromLevels(levels), dst, Hf, kDst, flags, cv::BORDER_REFLECT_101,
                                        cv::Scalar(), p);
                    return dst;
                });
                // dst is src itself.
                corpus.add("in-place/" + tail, [=] {
                    cv::Mat img = source(kSrc, type, 4);
                    mw::warpPerspective(img, img, Hf, img.size(), flags, cv::BORDER_TRANSPARENT, cv::Scalar(), p);
                    return img;
                });
            }
}

void addRemaps(Corpus& corpus) {
    // A smooth map with a fold and a seam, NaN entries and points far away.
    cv::Mat xy(kDst, CV_32FC2);
    for (int y = 0; y < kDst.height; ++y)
        for (int x = 0; x < kDst.width; ++x) {
            const float u = 1.7f * x + 0.02f * x * y - 8, v = 1.5f * y + 0.01f * x * x - 5;
            xy.at<cv::Vec2f>(y, x) = x < 40 ? cv::Vec2f(u, v) : cv::Vec2f(200 - 2.1f * x, v + 3);
        }
    xy.at<cv::Vec2f>(10, 10) = cv::Vec2f(NAN, 3);
    xy.at<cv::Vec2f>(20, 30) = cv::Vec2f(1e9f, 1e9f);
    cv::Mat planes[2];
    cv::split(xy, planes);
    cv::Mat fixed, index;
    cv::convertMaps(xy, cv::noArray(), fixed, index, CV_16SC2);
    cv::Mat magnify(kDst, CV_32FC2);
    for (int y = 0; y < kDst.height; ++y)
        for (int x = 0; x < kDst.width; ++x) magnify.at<cv::Vec2f>(y, x) = cv::Vec2f(0.4f * x + 3, 0.35f * y + 60);
    const std::vector<std::tuple<const char*, cv::Mat, cv::Mat>> maps = {
        {"32FC2", xy, cv::Mat()},      {"32FC1", planes[0], planes[1]},       {"16SC2", fixed, index},
        {"16SC2-int", fixed, cv::Mat()}, {"magnify", magnify, cv::Mat()}};
    for (const int type : {CV_8UC1, CV_8UC3, CV_16UC1, CV_16SC1, CV_32FC1, CV_32FC4, CV_64FC1, CV_8UC(6)})
        for (const auto& map : maps)
            for (const auto& interp : kInterpolations)
                for (const Filter& f : filters()) {
                    const std::string tail =
                        typeName(type) + "/" + std::get<0>(map) + "/" + interp.first + "/" + f.name;
                    const mw::WarpParams p = f.params;
                    const cv::Mat m1 = std::get<1>(map), m2 = std::get<2>(map);
                    const int interpolation = interp.second;
                    corpus.add("remap/" + tail, [=] {
                        cv::Mat dst;
                        mw::remap(source(kSrc, type, 5), dst, m1, m2, interpolation, cv::BORDER_CONSTANT,
                                  cv::Scalar(50, 60, 70, 80), p);
                        return dst;
                    });
                    corpus.add("remap-mipmap/" + tail, [=] {
                        cv::Mat dst = background(type);
                        mw::remap(mw::Mipmap(source(kSrc, type, 5)), dst, m1, m2, interpolation,
                                  cv::BORDER_TRANSPARENT, cv::Scalar(), p);
                        return dst;
                    });
                }
}

void addDegenerate(Corpus& corpus) {
    const std::vector<std::pair<const char*, cv::Matx33d>> matrices = {
        {"zero", cv::Matx33d::zeros()},
        {"rank1", cv::Matx33d(1, 2, 3, 2, 4, 6, 0, 0, 1)},
        {"rank2", cv::Matx33d(1, 2, 0, 2, 4, 0, 0, 0, 1)},
        {"nearly", cv::Matx33d(1, 2, 0, 1, 2 + 1e-12, 0, 0, 0, 1)},
        {"tiny", cv::Matx33d(1e-9, 0, 40, 0, 1e-9, 30, 0, 0, 1)},
        {"negative", cv::Matx33d(-0.3, -0.01, -20, 0.02, -0.31, -15, -0.0002, -0.0001, -1)},
        {"behind", cv::Matx33d(0.3, 0, 0, 0, 0.3, 0, 0, 0, -1)},
    };
    for (const int type : {CV_8UC3, CV_16SC1, CV_32FC1, CV_64FC1})
        for (const auto& m : matrices)
            for (const auto& border : {kBorders[0], kBorders[2], kBorders[5]})
                for (const int interp : {cv::INTER_NEAREST, cv::INTER_LINEAR})
                    for (const Filter& f : filters()) {
                        const std::string tail = typeName(type) + "/" + m.first + "/" + border.first + "/" +
                                                 (interp == cv::INTER_NEAREST ? "nearest" : "linear") + "/" + f.name;
                        const mw::WarpParams p = f.params;
                        const cv::Matx33d M = m.second;
                        const int mode = border.second;
                        corpus.add("singular/" + tail, [=] {
                            cv::Mat dst = background(type);
                            mw::warpPerspective(source(kSrc, type, 6), dst, M, kDst, interp, mode, cv::Scalar(5), p);
                            return dst;
                        });
                        corpus.add("singular-affine/" + tail, [=] {
                            cv::Mat dst = background(type);
                            mw::warpAffine(source(kSrc, type, 6), dst, cv::Mat(M).rowRange(0, 2), kDst, interp, mode,
                                           cv::Scalar(5), p);
                            return dst;
                        });
                    }
    // Float images holding NaN and Inf, and a NaN border value.
    for (const int type : {CV_32FC1, CV_64FC3})
        for (const Filter& f : filters())
            for (const Geometry& g : geometries()) {
                const mw::WarpParams p = f.params;
                const cv::Matx33d H = g.H;
                corpus.add("nonfinite/" + typeName(type) + "/" + f.name + "/" + g.name, [=] {
                    cv::Mat src = source(kSrc, type, 8);
                    for (int i = 0; i < 40; ++i) {
                        uchar* px = src.ptr(7 * i % kSrc.height) + (11 * i % kSrc.width) * src.elemSize();
                        const double v = i % 3 == 0 ? NAN : i % 3 == 1 ? HUGE_VAL : -HUGE_VAL;
                        if (CV_MAT_DEPTH(type) == CV_32F) *(float*)px = (float)v;
                        else *(double*)px = v;
                    }
                    cv::Mat dst;
                    mw::warpPerspective(src, dst, H, kDst, cv::INTER_CUBIC | cv::WARP_INVERSE_MAP,
                                        cv::BORDER_CONSTANT, cv::Scalar::all(NAN), p);
                    return dst;
                });
            }
}

//! Whether INTER_NEAREST computes the case: its path follows cv2's block
//! width, which follows the CPU, whatever the kernels' build.
bool isNearest(const std::string& name) { return name.find("/nearest") != std::string::npos; }

std::string nearestPath() { return cv::checkHardwareSupport(CV_CPU_AVX2) ? "nearest16" : "nearest8"; }

std::string kernelsPath(const char* build) { return std::string("kernels-") + build; }

//! What a run computes (--only): every path this CPU runs, one kernels'
//! build (its Highway name), or INTER_NEAREST's path ("nearest").
struct Selection {
    std::string only; //!< empty: every path
    bool nearest() const { return only.empty() || only == "nearest"; }
};

//! The kernels' builds to run: the one `selection` names, else the one
//! MIPWARP_KERNELS picks where it is set, else every build this CPU runs;
//! the lines of those skipped are said.
std::vector<const char*> buildsToRun(const Selection& selection) {
    if (selection.only == "nearest") return {};
    std::vector<const char*> builds;
    const char* forced = std::getenv("MIPWARP_KERNELS");
    if (selection.only.empty() && forced && *forced) return {mw::chooseKernels().name};
    for (const mw::KernelBuild& b : mw::kernelBuilds())
        if (b.supported && (selection.only.empty() || selection.only == b.name)) builds.push_back(b.name);
    return builds;
}

std::string hexOf(const cv::Mat& m) {
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", (unsigned long long)hashOf(m));
    return hex;
}

using Hashes = std::map<std::string, std::string>; //!< case -> hash

//! Every case's hash on every path this run takes, the kernels' builds best
//! first, then INTER_NEAREST's path.
std::vector<std::pair<std::string, Hashes>> computeAll(const Corpus& corpus, const Selection& selection = {}) {
    std::vector<std::pair<std::string, Hashes>> computed;
    for (const char* build : buildsToRun(selection)) {
        mw::capKernelsOnThisThread(build);
        computed.emplace_back(kernelsPath(build), Hashes());
        for (const auto& c : corpus.cases)
            if (!isNearest(c.first)) computed.back().second[c.first] = hexOf(c.second());
    }
    mw::capKernelsOnThisThread(nullptr);
    if (!selection.nearest()) return computed;
    computed.emplace_back(nearestPath(), Hashes());
    for (const auto& c : corpus.cases)
        if (isNearest(c.first)) computed.back().second[c.first] = hexOf(c.second());
    return computed;
}

bool ran(const std::vector<std::pair<std::string, Hashes>>& computed, const std::string& path) {
    return std::any_of(computed.begin(), computed.end(), [&](const auto& p) { return p.first == path; });
}

//! The recorded paths that compute case `name`, its reference path first:
//! for the filters the fallback build (the one any CPU runs).
std::vector<std::string> pathsOf(const std::string& name, const GoldenRecord& record) {
    const bool nearest = isNearest(name);
    std::vector<std::string> paths;
    for (const std::string& p : record.paths())
        if ((p.rfind("nearest", 0) == 0) == nearest) paths.push_back(p);
    const auto it = std::find(paths.begin(), paths.end(), kernelsPath(mw::kernelBuilds().back().name));
    if (it != paths.end()) std::rotate(paths.begin(), it, it + 1);
    return paths;
}

//! The hashes hold where OpenCV's own kernels (the pyramid's cv::resize, the
//! sources' conversions) round as they did for the record. On x86-64, CPUs
//! with AVX2, whose AVX2 code they take: without it (OPENCV_CPU_DISABLE=AVX2
//! shows) some float sums round otherwise. On aarch64, every CPU: Debian's
//! arm64 OpenCV has NEON as its baseline and dispatches nothing, but rounds
//! otherwise than x86-64's, so aarch64 has a record of its own
//! (bench/golden/hashes-aarch64.txt, recorded under qemu, which computes
//! ARM floating point as the architecture defines it).
#if defined(__aarch64__)
constexpr int kRecordedOn = CV_CPU_NEON;
constexpr const char* kRecordedOnName = "NEON";
#else
constexpr int kRecordedOn = CV_CPU_AVX2;
constexpr const char* kRecordedOnName = "AVX2";
#endif
constexpr int kSkipped = 77; //!< the exit status that ctest reads as a skipped test (bench/CMakeLists.txt)

int list(const Corpus& corpus) {
    for (const auto& path : computeAll(corpus))
        for (const auto& c : corpus.cases)
            if (path.second.count(c.first)) std::cout << path.first << " " << c.first << " " << path.second.at(c.first) << "\n";
    return 0;
}

int write(const Corpus& corpus, const std::string& file) {
    if (!cv::checkHardwareSupport(kRecordedOn)) {
        std::fprintf(stderr, "mipwarp_golden: record on a CPU with %s (OpenCV's own kernels round otherwise)\n",
                     kRecordedOnName);
        return 2;
    }
    GoldenRecord record = GoldenRecord::read(file);
    const GoldenRecord before = record;
    const auto computed = computeAll(corpus);
    for (const auto& path : computed) record.record(path.first, path.second);
    std::map<std::string, std::string> twins; // a path not run here -> its twin
    for (const std::string& p : before.paths()) {
        if (ran(computed, p)) continue;
        for (const auto& q : computed) {
            // (Over the cases the path records: a kernels' build has no hash of the nearest paths' cases.)
            int shared = 0;
            const bool equal = std::all_of(corpus.cases.begin(), corpus.cases.end(), [&](const auto& c) {
                const std::string h = before.hash(p, c.first);
                shared += !h.empty();
                return h.empty() || h == before.hash(q.first, c.first);
            });
            if (!equal || shared == 0) continue;
            record.record(p, q.second);
            twins[p] = q.first;
            break;
        }
    }
    std::vector<std::pair<std::string, std::vector<std::string>>> cases;
    for (const auto& c : corpus.cases) cases.emplace_back(c.first, pathsOf(c.first, record));
    record.write(file, cases);
    for (const std::string& p : record.paths())
        if (twins.count(p))
            std::printf("inferred %s (not run here): %s's hashes, equal to its on every recorded case\n", p.c_str(),
                        twins[p].c_str());
        else std::printf("%s %s\n", ran(computed, p) ? "recorded" : "kept (not run here)", p.c_str());
    std::printf("wrote %zu cases to %s\n", cases.size(), file.c_str());
    return 0;
}

//! Whether `name` is "nearest" or a kernels' build; throws, listing them, where it is neither.
void checkSelectable(const std::string& name) {
    std::string names = "nearest";
    for (const mw::KernelBuild& b : mw::kernelBuilds()) {
        if (name == b.name) return;
        names += std::string(", ") + b.name;
    }
    if (name != "nearest") throw std::runtime_error("--only " + name + " names no path; the paths: " + names);
}

int check(const Corpus& corpus, const std::string& file, const Selection& selection) {
    if (!cv::checkHardwareSupport(kRecordedOn)) {
        std::printf("skipped: the record holds the hashes of CPUs with %s, whose OpenCV kernels round otherwise\n",
                    kRecordedOnName);
        return kSkipped;
    }
    if (!selection.only.empty()) checkSelectable(selection.only);
    const GoldenRecord record = GoldenRecord::read(file);
    const auto computed = computeAll(corpus, selection);
    if (computed.empty()) {
        std::printf("skipped: this CPU does not run the %s build\n", selection.only.c_str());
        return kSkipped;
    }
    int differ = 0, missing = 0, same = 0;
    for (const auto& path : computed) {
        if (!record.records(path.first)) {
            ++missing;
            std::printf("not recorded: path %s (record it with --write on this machine)\n", path.first.c_str());
            continue;
        }
        for (const auto& c : corpus.cases) {
            const auto it = path.second.find(c.first);
            if (it == path.second.end()) continue;
            const std::string expected = record.hash(path.first, c.first);
            if (expected.empty()) ++missing, std::printf("not recorded: %s %s\n", path.first.c_str(), c.first.c_str());
            else if (expected != it->second) ++differ, std::printf("differs: %s %s\n", path.first.c_str(), c.first.c_str());
            else ++same;
        }
    }
    for (const std::string& p : record.paths())
        std::printf("%s path %s\n", ran(computed, p) ? "checked" : "skipped (this CPU, MIPWARP_KERNELS or --only does not run it)",
                    p.c_str());
    std::printf("%d case hashes on %zu paths: %d same, %d differ, %d not recorded\n", same + differ + missing,
                computed.size(), same, differ, missing);
    return differ || missing ? 1 : 0;
}

} // namespace

int main(int argc, char** argv) {
    const std::string mode = argc > 1 ? argv[1] : "--list";
    const std::string file = argc > 2 ? argv[2] : "";
    Selection selection;
    if (mode == "--check" && argc == 5 && std::string(argv[3]) == "--only") selection.only = argv[4];
    if ((mode != "--list" && mode != "--check" && mode != "--write") || (mode != "--list" && file.empty()) ||
        argc > (selection.only.empty() ? 3 : 5)) {
        std::fprintf(stderr, "usage: mipwarp_golden --check FILE [--only BUILD|nearest] | --write FILE | --list\n");
        return 2;
    }
    Corpus corpus;
    addWarps(corpus);
    addOverloads(corpus);
    addRemaps(corpus);
    addDegenerate(corpus);
    try {
        if (mode == "--list") return list(corpus);
        return mode == "--write" ? write(corpus, file) : check(corpus, file, selection);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mipwarp_golden: %s\n", e.what());
        return 2;
    }
}
