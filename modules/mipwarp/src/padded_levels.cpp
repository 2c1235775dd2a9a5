#include "padded_levels.hpp"

#include "work_type.hpp"

namespace cv {
namespace mipwarp {
namespace {

//! Level-0 indices [from, to) of one axis, each read `times` times.
struct Run {
    int from, to, times;
};

//! The runs of an axis of `size` that its border-extended indices [a, a + n)
//! read under `mode` (borderIndex's modes but BORDER_CONSTANT's, walked a run
//! at a time, so that a long stretch costs what its turns cost), whole
//! periods at once: a coarse level's block over a thin image (2^15 texels
//! across a 1-texel axis) wraps or reflects thousands of times, and each run
//! is summed on every row of the image.
std::vector<Run> axisRuns(int a, int n, int size, int mode) {
    const auto mod = [](int i, int p) {
        const int r = i % p;
        return r < 0 ? r + p : r;
    };
    const bool reflects = mode == BORDER_REFLECT || (mode == BORDER_REFLECT_101 && size > 1);
    const int period = mode == BORDER_WRAP ? size : reflects ? 2 * size - 2 * (mode == BORDER_REFLECT_101) : 0;
    std::vector<Run> runs;
    for (int i = a, end = a + n; i < end;) {
        const int left = end - i;
        int t;
        if (period > 0 && mod(i, period) == 0 && left >= 2 * period) {
            const int times = left / period;
            for (const Run& r : axisRuns(i, period, size, mode)) runs.push_back({r.from, r.to, r.times * times});
            t = times * period;
        } else if (i >= 0 && i < size) {
            t = std::min(left, size - i);
            runs.push_back({i, i + t, 1});
        } else if (mode == BORDER_WRAP) {
            const int r = mod(i, size);
            t = std::min(left, size - r);
            runs.push_back({r, r + t, 1});
        } else if (reflects) {
            // fedcba|abcdefgh|hgfedcb and gfedcb|abcdefgh|gfedcba: a period
            // ascends the axis, then descends it (less its ends under 101).
            const int skip = mode == BORDER_REFLECT_101;
            const int r = mod(i, period);
            if (r < size) {
                t = std::min(left, size - r);
                runs.push_back({r, r + t, 1});
            } else {
                const int first = period - 1 + skip - r; // descending from here
                t = std::min(left, period - r);
                runs.push_back({first - t + 1, first + 1, 1});
            }
        } else { // BORDER_REPLICATE, and BORDER_REFLECT_101 of a single texel
            t = i < 0 ? std::min(left, -i) : left;
            const int edge = i < 0 ? 0 : size - 1;
            runs.push_back({edge, edge + 1, t});
        }
        i += t;
    }
    return runs;
}

//! What the margin texels of level k read of level 0, under a mode whose
//! border is the image extended: the level's edge columns (the margin's, and
//! the partial last one) and edge rows, each with its block's runs, and the
//! sums over each edge column's block on every level-0 row, and over each
//! edge row's block on every level-0 column.
struct EdgeLevel {
    int k, n;       //!< the level, and 2^k
    Size size;      //!< the level's texels
    Size full;      //!< its texels that cover 2^k x 2^k pixels of the image
    std::vector<int> us, vs;
    std::vector<std::vector<Run>> xRuns, yRuns;
    std::vector<double> columnSums; //!< us x image rows x channels
    std::vector<double> rowSums;    //!< vs x image columns x channels
    //! The sums' counts of pixels that are not NaN, alike, for an image that
    //! has NaN (empty otherwise: every block counts its 2^k x 2^k pixels).
    std::vector<double> columnCounts, rowCounts;

    EdgeLevel(int level, Size levelSize, Size image, int margin, int mode, int cn)
        : k(level), n(1 << level), size(levelSize), full(image.width >> level, image.height >> level) {
        for (int u = -margin; u < size.width + margin; ++u)
            if (u < 0 || u >= full.width) us.push_back(u), xRuns.push_back(axisRuns(u * n, n, image.width, mode));
        for (int v = -margin; v < size.height + margin; ++v)
            if (v < 0 || v >= full.height) vs.push_back(v), yRuns.push_back(axisRuns(v * n, n, image.height, mode));
        columnSums.assign(us.size() * image.height * cn, 0.0);
        rowSums.assign(vs.size() * image.width * cn, 0.0);
    }
};

//! Fills every EdgeLevel's sums of the texels' differences from `ref`, so
//! that a constant image pads exactly, in one pass over its rows. A finite
//! image is summed through prefixes (a row's along it, and the rows' running
//! sum at the rows where an edge row's run starts or ends), so that a coarse
//! level's blocks cost what the finer ones' cost; one with a NaN or an
//! infinity term by term, so that it reaches only the sums that weigh it,
//! with the counts of the pixels that are not NaN, which a margin texel's
//! mean leaves out as the pyramid does its children (valid_mean.hpp): a
//! hole stays local, past the edge too.
template <typename T>
void sumEdges(const Mat& image, const std::vector<double>& ref, std::vector<EdgeLevel>& levels) {
    const int W = image.cols, H = image.rows, cn = image.channels(), rowLength = W * cn;
    const bool finite = !std::is_floating_point<T>::value || checkRange(image);
    if (!finite)
        for (EdgeLevel& level : levels) {
            level.columnCounts.assign(level.columnSums.size(), 0.0);
            level.rowCounts.assign(level.rowSums.size(), 0.0);
        }
    struct Event {
        int row;
        double* sums;
        double times;
    };
    std::vector<Event> events; // at `row`, sums += times * (the sum of the rows above it)
    for (EdgeLevel& level : levels)
        for (size_t e = 0; e < level.vs.size(); ++e)
            for (const Run& r : level.yRuns[e]) {
                double* sums = level.rowSums.data() + e * rowLength;
                events.push_back({r.from, sums, -(double)r.times});
                events.push_back({r.to, sums, (double)r.times});
            }
    std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.row < b.row; });
    std::vector<double> prefix(rowLength + cn, 0.0), above(rowLength, 0.0), difference(rowLength), valid(rowLength);
    size_t next = 0;
    for (int y = 0; y <= H; ++y) {
        for (; finite && next < events.size() && events[next].row == y; ++next)
            for (int i = 0; i < rowLength; ++i) events[next].sums[i] += events[next].times * above[i];
        if (y == H) break;
        for (int i = 0; i < rowLength; ++i) {
            const double t = image.ptr<T>(y)[i];
            valid[i] = std::isnan(t) ? 0.0 : 1.0;
            difference[i] = std::isnan(t) ? 0.0 : t - ref[i % cn];
        }
        const double* row = difference.data();
        if (finite)
            for (int i = 0; i < rowLength; ++i) prefix[i + cn] = prefix[i] + row[i], above[i] += row[i];
        for (EdgeLevel& level : levels) {
            for (size_t e = 0; e < level.us.size(); ++e) {
                double* sum = level.columnSums.data() + (e * H + y) * cn;
                for (const Run& r : level.xRuns[e])
                    for (int c = 0; c < cn; ++c) {
                        if (finite) {
                            sum[c] += r.times * (prefix[r.to * cn + c] - prefix[r.from * cn + c]);
                            continue;
                        }
                        double s = 0, count = 0;
                        for (int x = r.from; x < r.to; ++x) s += row[x * cn + c], count += valid[x * cn + c];
                        sum[c] += r.times * s;
                        level.columnCounts[(e * H + y) * cn + c] += r.times * count;
                    }
            }
            if (finite) continue;
            for (size_t e = 0; e < level.vs.size(); ++e)
                for (const Run& r : level.yRuns[e])
                    if (y >= r.from && y < r.to)
                        for (int i = 0; i < rowLength; ++i) {
                            level.rowSums[e * rowLength + i] += r.times * row[i];
                            level.rowCounts[e * rowLength + i] += r.times * valid[i];
                        }
        }
    }
}

//! The edge texels of `level`'s padded view from its sums: each `ref` and the
//! sum of its block's differences from it over the extended image, divided
//! by the block's 2^k x 2^k pixels, or by those that are not NaN (NaN where
//! none is) where it counted them. An edge column's blocks are runs of its
//! sums down the image's rows, summed through their prefixes where the image
//! is finite (a coarse level's block spans 2^k rows), term by term where it
//! counted, so that an infinity reaches only the blocks that hold it.
template <typename T>
void fillEdges(const EdgeLevel& level, const std::vector<double>& ref, Size image, int margin, int mode, Mat& inside) {
    const int cn = inside.channels(), n = level.n, H = image.height;
    const bool counted = !level.columnCounts.empty();
    const auto mean = [&](int c, double sum, double count) {
        if (!counted) return saturate_cast<T>(ref[c] + sum / ((double)n * n));
        return count > 0 ? saturate_cast<T>(ref[c] + sum / count) : saturate_cast<T>(std::nan(""));
    };
    const auto texel = [&](int u, int v) { return (T*)(inside.data + v * (ptrdiff_t)inside.step[0]) + u * cn; };
    // Each margin row's block of image rows, alike for every edge column.
    std::vector<std::vector<Run>> blockRows;
    for (int v = -margin; v < level.size.height + margin; ++v) blockRows.push_back(axisRuns(v * n, n, H, mode));
    std::vector<double> sum(cn), count(cn), prefix(counted ? 0 : (size_t)(H + 1) * cn, 0.0);
    for (size_t e = 0; e < level.us.size(); ++e) {
        const double* sums = level.columnSums.data() + e * H * cn;
        const double* counts = counted ? level.columnCounts.data() + e * H * cn : nullptr;
        if (!counted)
            for (int i = 0; i < H * cn; ++i) prefix[i + cn] = prefix[i] + sums[i];
        for (int v = -margin; v < level.size.height + margin; ++v) {
            std::fill(sum.begin(), sum.end(), 0.0);
            std::fill(count.begin(), count.end(), 0.0);
            for (const Run& r : blockRows[v + margin])
                for (int c = 0; c < cn; ++c) {
                    if (!counted) {
                        sum[c] += r.times * (prefix[r.to * cn + c] - prefix[r.from * cn + c]);
                        continue;
                    }
                    for (int y = r.from; y < r.to; ++y)
                        sum[c] += r.times * sums[y * cn + c], count[c] += r.times * counts[y * cn + c];
                }
            T* out = texel(level.us[e], v);
            for (int c = 0; c < cn; ++c) out[c] = mean(c, sum[c], count[c]);
        }
    }
    for (size_t e = 0; e < level.vs.size(); ++e) {
        const size_t at = e * image.width * cn;
        T* out = texel(0, level.vs[e]);
        for (int u = 0; u < level.full.width; ++u, out += cn)
            for (int c = 0; c < cn; ++c) {
                double s = 0, valid = 0;
                for (int x = u * n; x < (u + 1) * n; ++x) {
                    s += level.rowSums[at + x * cn + c];
                    if (counted) valid += level.rowCounts[at + x * cn + c];
                }
                out[c] = mean(c, s, valid);
            }
    }
}

//! BORDER_CONSTANT's partial last column and row of level k: the texel's
//! mean over the pixels of the image it covers, and the border value over the
//! rest of its block.
template <typename T>
void dilutePartial(Mat& inside, int k, Size image, const Scalar& borderValue) {
    const int n = 1 << k, cn = inside.channels();
    const int lastX = inside.cols - 1, lastY = inside.rows - 1;
    const int coverX = image.width - lastX * n, coverY = image.height - lastY * n;
    const double area = (double)n * n;
    const auto dilute = [&](int u, int v) {
        const double outside = 1.0 - (double)(u == lastX ? coverX : n) * (v == lastY ? coverY : n) / area;
        T* texel = inside.ptr<T>(v) + u * cn;
        for (int c = 0; c < cn; ++c)
            texel[c] = saturate_cast<T>(texel[c] + (saturate_cast<T>(borderValue[c]) - (double)texel[c]) * outside);
    };
    if (coverX < n)
        for (int v = 0; v <= lastY; ++v) dilute(lastX, v);
    if (coverY < n)
        for (int u = 0; u < (coverX < n ? lastX : lastX + 1); ++u) dilute(u, lastY);
}

} // namespace

int levelMargin(const glm::dmat3* toSource, Size srcSize, Size dsize, int borderMode, int last) {
    if ((size_t)srcSize.area() > kExactEdgePixels) return 0;
    const bool extends = borderMode != BORDER_CONSTANT && borderMode != BORDER_TRANSPARENT;
    if (!toSource || !extends || last > 0) return kLevelMargin;
    double past = 0; // level-0 texels past the source's edges, [-1/2, size - 1/2)
    for (const double X : {-0.5, dsize.width - 0.5})
        for (const double Y : {-0.5, dsize.height - 0.5}) {
            const glm::dvec3 h = *toSource * glm::dvec3(X, Y, 1.0);
            if (!(h.z > 0)) return kLevelMargin; // the horizon in view: no bound
            const glm::dvec2 p(h.x / h.z, h.y / h.z);
            past = std::max({past, -0.5 - p.x, p.x - (srcSize.width - 0.5), -0.5 - p.y, p.y - (srcSize.height - 0.5)});
        }
    if (!std::isfinite(past)) return kLevelMargin;
    // The padded copy is written on every call: at most kPaddedShare times
    // the texels of the source and the destination together, the largest
    // margin m with (W + 2m)(H + 2m) within it (a thin source under a wide
    // destination would otherwise pad into gigapixels).
    const double W = srcSize.width, H = srcSize.height;
    const double budget = kPaddedShare * (W * H + (double)dsize.area());
    const double affordable = std::floor((std::sqrt((W - H) * (W - H) + 4 * budget) - (W + H)) / 4);
    const double extra = std::min({std::ceil(past), std::max(W, H), std::max(0.0, affordable - kLevelMargin)});
    return kLevelMargin + (int)extra;
}

PaddedLevels::PaddedLevels(const Mipmap& pyramid, int last, int margin, int borderMode, const Scalar& borderValue)
    : margin_(margin) {
    const Mat& image = pyramid.level(0);
    // No margin (levelMargin, past kExactEdgePixels): the levels as they are.
    if (margin == 0) {
        for (int k = 0; k <= last; ++k) inside_.push_back(pyramid.level(k));
        return;
    }
    // Under the modes that extend the image, level k > 0 is copied and its
    // edges are then made from the image (EdgeLevel); BORDER_TRANSPARENT
    // clamps each level's own texels.
    const bool extends = borderMode != BORDER_CONSTANT && borderMode != BORDER_TRANSPARENT;
    std::vector<EdgeLevel> edges;
    for (int k = 0; k <= last; ++k) {
        const Mat& level = pyramid.level(k);
        const int mode = borderMode == BORDER_TRANSPARENT ? BORDER_REPLICATE : k > 0 && extends ? BORDER_CONSTANT : borderMode;
        Mat padded;
        copyMakeBorder(level, padded, margin, margin, margin, margin, mode | BORDER_ISOLATED, borderValue);
        inside_.push_back(padded(Rect(margin, margin, level.cols, level.rows)));
        if (k > 0 && extends) edges.emplace_back(k, level.size(), image.size(), margin, borderMode, image.channels());
    }
    withDepth(image.depth(), [&](auto t) {
        using T = decltype(t);
        if (borderMode == BORDER_CONSTANT)
            for (int k = 1; k <= last; ++k) dilutePartial<T>(inside_[k], k, image.size(), borderValue);
        if (edges.empty()) return;
        std::vector<double> ref(image.channels(), 0.0); // the first texel, where finite
        for (int c = 0; c < image.channels(); ++c)
            if (std::isfinite((double)image.ptr<T>(0)[c])) ref[c] = image.ptr<T>(0)[c];
        sumEdges<T>(image, ref, edges);
        for (const EdgeLevel& e : edges) fillEdges<T>(e, ref, image.size(), margin, borderMode, inside_[e.k]);
    });
}

} // namespace mipwarp
} // namespace cv
