// mipwarp_bench: mipwarp beside OpenCV's own warps and pyramid, from the same
// OpenCV build, in one process, with the same thread count for both.
//
// Every measurement is a median over repetitions after a warm-up, and the
// methods of one (workload, type, threads) cell run interleaved, one call of
// each per round, so that the load of a shared machine falls on all of them
// alike and the ratios stay meaningful when the absolute times do not.
//
//   mipwarp_bench [--texture N] [--workloads a,b,c,d] [--types 8UC1,8UC3,8UC4,32FC1]
//                 [--threads 1,2] [--methods cv_linear,...,mw_gauss32] [--reps R] [--warmup W]
//   mipwarp_bench --pyramid [--texture N] [--types ...] [--threads ...] [--reps R]
//   mipwarp_bench --memory METHOD [--texture N] [--workloads a] [--types 8UC3]
//   mipwarp_bench --info
//   mipwarp_bench --matrices [--texture N] [--workloads ...]   (for bench_python.py)
//
// Output: one JSON object per line, for bench/run_perf.py.
#include <opencv2/mipwarp.hpp>

#include <opencv2/core/utility.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace mw = cv::mipwarp;

namespace {

const cv::Size kDst(1920, 1080);

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    for (std::string item; std::getline(in, item, ',');)
        if (!item.empty()) out.push_back(item);
    return out;
}

// The destination-to-source homography of a workload (used with
// WARP_INVERSE_MAP by both libraries): the destination's outer edges, at
// -1/2 and size - 1/2, go to a quad that lies inside the texture, so the
// texture covers every destination pixel.
cv::Matx33d workload(char name, int n) {
    const float s = n / 4096.0f; // the quads are drawn for 4096 and scale with --texture
    const float W = kDst.width - 0.5f, H = kDst.height - 0.5f;
    const std::vector<cv::Point2f> dst = {{-0.5f, -0.5f}, {W, -0.5f}, {W, H}, {-0.5f, H}};
    std::vector<cv::Point2f> src;
    switch (name) {
    case 'a': // ground plane: 1 texel per pixel across the bottom row, 2.1 x 8 at the top
        src = {{0, 0}, {4095, 0}, {3007.5f, 4095}, {1087.5f, 4095}};
        break;
    case 'b': // a document in keystone perspective: about 2x across, 3.3-3.8x down
        src = {{300, 250}, {3800, 120}, {3950, 3950}, {150, 3800}};
        break;
    case 'c': // a uniform 2x shrink per axis, 3840x2160 to 1920x1080 (4x fewer pixels)
        src = {{128, 968}, {3968, 968}, {3968, 3128}, {128, 3128}};
        break;
    default: // 'd', a uniform 2x magnification
        src = {{1000, 1000}, {1960, 1000}, {1960, 1540}, {1000, 1540}};
        break;
    }
    for (auto& p : src) p = p * s;
    return cv::Matx33d(cv::getPerspectiveTransform(dst, src));
}

// Footprint side sqrt(|det J|) of the workload at the destination's corners
// and centre, to document the minification each one spans.
std::pair<double, double> scaleRange(const cv::Matx33d& H) {
    double lo = 1e300, hi = 0;
    for (double y : {0.0, kDst.height / 2.0, kDst.height - 1.0})
        for (double x : {0.0, kDst.width / 2.0, kDst.width - 1.0}) {
            const auto map = [&](double X, double Y) {
                const cv::Vec3d q = H * cv::Vec3d(X, Y, 1);
                return cv::Vec2d(q[0] / q[2], q[1] / q[2]);
            };
            const cv::Vec2d du = (map(x + 0.5, y) - map(x - 0.5, y)), dv = (map(x, y + 0.5) - map(x, y - 0.5));
            const double side = std::sqrt(std::abs(du[0] * dv[1] - du[1] * dv[0]));
            lo = std::min(lo, side);
            hi = std::max(hi, side);
        }
    return {lo, hi};
}

int parseType(const std::string& t) {
    if (t == "8UC1") return CV_8UC1;
    if (t == "8UC3") return CV_8UC3;
    if (t == "8UC4") return CV_8UC4;
    if (t == "32FC1") return CV_32FC1;
    if (t == "32FC3") return CV_32FC3;
    throw std::runtime_error("unknown type " + t);
}

// A texture with detail at every scale: uniform noise, which is also the
// worst case for any cache of decoded texels.
cv::Mat makeTexture(int n, int type) {
    cv::Mat tex(n, n, type);
    cv::RNG rng(12345);
    if (CV_MAT_DEPTH(type) == CV_8U) rng.fill(tex, cv::RNG::UNIFORM, 0, 256);
    else rng.fill(tex, cv::RNG::UNIFORM, 0.0, 1.0);
    return tex;
}

struct Method {
    std::string name;
    std::function<void()> run;
};

// The methods that fill `dst` from `tex` under H. mw_* run the one-shot
// entry point (pyramid included) unless they end in "_pre", which warp a
// Mipmap built beforehand.
std::vector<Method> warpMethods(const std::vector<std::string>& names, const cv::Mat& tex, const mw::Mipmap& pyr,
                                const cv::Matx33d& H, cv::Mat& dst) {
    std::vector<Method> out;
    const int inv = cv::WARP_INVERSE_MAP;
    const int border = cv::BORDER_REPLICATE;
    for (const std::string& name : names) {
        std::function<void()> f;
        const auto cvWarp = [&, inv, border](int interp) {
            return [&, interp, inv, border] { cv::warpPerspective(tex, dst, H, kDst, interp | inv, border); };
        };
        const auto mwWarp = [&, inv, border](int filter, int texels, bool prebuilt) {
            mw::WarpParams p;
            p.filter = filter;
            p.texels = texels;
            if (prebuilt)
                return std::function<void()>(
                    [&, p, inv, border] { mw::warpPerspective(pyr, dst, H, kDst, cv::INTER_LINEAR | inv, border, {}, p); });
            return std::function<void()>(
                [&, p, inv, border] { mw::warpPerspective(tex, dst, H, kDst, cv::INTER_LINEAR | inv, border, {}, p); });
        };
        const bool pre = name.size() > 4 && name.compare(name.size() - 4, 4, "_pre") == 0;
        const std::string base = pre ? name.substr(0, name.size() - 4) : name;
        if (base == "cv_nearest") f = cvWarp(cv::INTER_NEAREST);
        else if (base == "cv_linear") f = cvWarp(cv::INTER_LINEAR);
        else if (base == "cv_cubic") f = cvWarp(cv::INTER_CUBIC);
        else if (base == "cv_lanczos4") f = cvWarp(cv::INTER_LANCZOS4);
        else if (base.rfind("mw_gauss", 0) == 0) f = mwWarp(mw::FILTER_GAUSSIAN, std::stoi(base.substr(8)), pre);
        else if (base == "mw_trilinear") f = mwWarp(mw::FILTER_TRILINEAR, 32, pre);
        else if (base == "mw_ewa") f = mwWarp(mw::FILTER_EWA, 32, pre);
        else throw std::runtime_error("unknown method " + name);
        out.push_back({name, f});
    }
    return out;
}

// CPU time of the whole process (every thread), in seconds.
double cpuSeconds() {
    rusage u;
    getrusage(RUSAGE_SELF, &u);
    return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Timing {
    double wall, cpu;
};

// Wall time, and the CPU time that all threads spent: on a machine that other
// jobs share, a second thread may get no core of its own, and cpu / wall then
// tells a parallel loop that does not scale from one that was not given the cores.
Timing seconds(const std::function<void()>& f) {
    const double c0 = cpuSeconds();
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return {wall, cpuSeconds() - c0};
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Runs the methods interleaved and prints one JSON line per method.
void measure(const std::vector<Method>& methods, int warmup, int reps, const std::string& cell) {
    std::vector<std::vector<double>> times(methods.size()), cpu(methods.size());
    for (int r = 0; r < warmup + reps; ++r)
        for (size_t m = 0; m < methods.size(); ++m) {
            const Timing t = seconds(methods[m].run);
            if (r < warmup) continue;
            times[m].push_back(t.wall);
            cpu[m].push_back(t.cpu);
        }
    for (size_t m = 0; m < methods.size(); ++m) {
        const auto& t = times[m];
        std::printf("{%s, \"method\": \"%s\", \"median_ms\": %.3f, \"min_ms\": %.3f, \"max_ms\": %.3f, "
                    "\"cpu_ms\": %.3f, \"reps\": %d}\n",
                    cell.c_str(), methods[m].name.c_str(), 1e3 * median(t), 1e3 * *std::min_element(t.begin(), t.end()),
                    1e3 * *std::max_element(t.begin(), t.end()), 1e3 * median(cpu[m]), reps);
        std::fflush(stdout);
    }
}

// Distinct threads that run the bodies of one parallel_for_: the check that
// cv::setNumThreads really sets what mipwarp (which runs on parallel_for_) and
// OpenCV use in this process.
int threadsSeen() {
    std::mutex lock;
    std::set<std::thread::id> ids;
    cv::parallel_for_(cv::Range(0, 64), [&](const cv::Range&) {
        const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(2);
        while (std::chrono::steady_clock::now() < until) {
        }
        std::lock_guard<std::mutex> g(lock);
        ids.insert(std::this_thread::get_id());
    }, 64);
    return (int)ids.size();
}

long statusKb(const char* key) {
    std::ifstream in("/proc/self/status");
    for (std::string line; std::getline(in, line);)
        if (line.rfind(key, 0) == 0) return std::stol(line.substr(std::strlen(key)));
    return -1;
}

// Bytes of a pyramid's levels above the source.
size_t pyramidBytes(const std::vector<cv::Mat>& levels) {
    size_t b = 0;
    for (size_t i = 1; i < levels.size(); ++i) b += levels[i].total() * levels[i].elemSize();
    return b;
}

struct Options {
    int texture = 4096, reps = 5, warmup = 1;
    std::vector<std::string> workloads = {"a"}, types = {"8UC3"}, threads = {"1", "2"};
    std::vector<std::string> methods = {"cv_linear", "cv_cubic", "cv_lanczos4", "mw_gauss16", "mw_gauss32",
                                        "mw_gauss64", "mw_trilinear"};
    std::string mode = "warp", memoryMethod;
};

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const auto next = [&]() -> std::string {
            if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
            return argv[++i];
        };
        if (a == "--texture") o.texture = std::stoi(next());
        else if (a == "--reps") o.reps = std::stoi(next());
        else if (a == "--warmup") o.warmup = std::stoi(next());
        else if (a == "--workloads") o.workloads = split(next());
        else if (a == "--types") o.types = split(next());
        else if (a == "--threads") o.threads = split(next());
        else if (a == "--methods") o.methods = split(next());
        else if (a == "--pyramid") o.mode = "pyramid";
        else if (a == "--info") o.mode = "info";
        else if (a == "--matrices") o.mode = "matrices";
        else if (a == "--memory") o.mode = "memory", o.memoryMethod = next();
        else throw std::runtime_error("unknown option " + a);
    }
    return o;
}

void info() {
    const std::string b = cv::getBuildInformation();
    std::string framework = "?";
    const size_t at = b.find("Parallel framework:");
    if (at != std::string::npos) {
        const size_t from = b.find_first_not_of(' ', at + 19);
        framework = b.substr(from, b.find('\n', from) - from);
    }
    std::printf("{\"opencv\": \"%s\", \"parallel_framework\": \"%s\", \"default_threads\": %d", CV_VERSION,
                framework.c_str(), cv::getNumThreads());
    for (int n : {1, 2}) {
        cv::setNumThreads(n);
        std::printf(", \"threads_seen_at_%d\": %d", n, threadsSeen());
    }
    // What the machine gives two threads right now: a loop of pure arithmetic,
    // no memory traffic, whose speed-up is 2 on two free cores.
    const auto spin = [] {
        cv::parallel_for_(cv::Range(0, 64), [](const cv::Range& r) {
            volatile double x = 0;
            for (int i = r.start; i < r.end; ++i)
                for (int k = 0; k < 1000000; ++k) x = x + k;
        });
    };
    double wall[2];
    for (int n : {1, 2}) {
        cv::setNumThreads(n);
        wall[n - 1] = seconds(spin).wall;
    }
    std::printf(", \"spin_speedup_at_2\": %.2f}\n", wall[0] / wall[1]);
}

// The workloads' destination-to-source matrices, so that other harnesses
// (bench_python.py) time the same warps.
void printMatrices(const Options& o) {
    for (const std::string& w : o.workloads) {
        const cv::Matx33d H = workload(w[0], o.texture);
        std::printf("{\"kind\": \"matrix\", \"workload\": \"%s\", \"texture\": %d, \"dsize\": [%d, %d], \"M\": [",
                    w.c_str(), o.texture, kDst.width, kDst.height);
        for (int i = 0; i < 9; ++i) std::printf("%s%.17g", i ? ", " : "", H.val[i]);
        std::printf("]}\n");
    }
}

void runWarps(const Options& o) {
    for (const std::string& type : o.types) {
        const cv::Mat tex = makeTexture(o.texture, parseType(type));
        const mw::Mipmap pyr(tex);
        for (const std::string& w : o.workloads) {
            const cv::Matx33d H = workload(w[0], o.texture);
            const auto range = scaleRange(H);
            for (const std::string& t : o.threads) {
                cv::setNumThreads(std::stoi(t));
                cv::Mat dst(kDst, tex.type());
                const auto methods = warpMethods(o.methods, tex, pyr, H, dst);
                char cell[256];
                std::snprintf(cell, sizeof cell,
                              "\"kind\": \"warp\", \"workload\": \"%s\", \"type\": \"%s\", \"threads\": %s, "
                              "\"texture\": %d, \"scale_lo\": %.2f, \"scale_hi\": %.2f",
                              w.c_str(), type.c_str(), t.c_str(), o.texture, range.first, range.second);
                measure(methods, o.warmup, o.reps, cell);
            }
        }
    }
}

// The pyramid build against cv::buildPyramid to the same depth (down to 1x1).
void runPyramid(const Options& o) {
    for (const std::string& type : o.types) {
        const cv::Mat tex = makeTexture(o.texture, parseType(type));
        const int depth = mw::Mipmap(tex).levels() - 1;
        std::vector<cv::Mat> cvLevels;
        for (const std::string& t : o.threads) {
            cv::setNumThreads(std::stoi(t));
            const std::vector<Method> methods = {
                {"mw_mipmap", [&] { mw::Mipmap m(tex); }},
                {"cv_buildPyramid", [&] { cv::buildPyramid(tex, cvLevels, depth); }},
            };
            char cell[256];
            std::snprintf(cell, sizeof cell,
                          "\"kind\": \"pyramid\", \"type\": \"%s\", \"threads\": %s, \"texture\": %d, \"levels\": %d",
                          type.c_str(), t.c_str(), o.texture, depth + 1);
            measure(methods, o.warmup, o.reps, cell);
        }
        const mw::Mipmap m(tex);
        std::vector<cv::Mat> levels;
        for (int i = 0; i < m.levels(); ++i) levels.push_back(m.level(i));
        std::printf("{\"kind\": \"pyramid_bytes\", \"type\": \"%s\", \"texture\": %d, \"source_bytes\": %zu, "
                    "\"mipmap_extra_bytes\": %zu, \"buildPyramid_extra_bytes\": %zu}\n",
                    type.c_str(), o.texture, tex.total() * tex.elemSize(), pyramidBytes(levels),
                    pyramidBytes(cvLevels));
    }
}

// Peak resident memory that one call adds above the texture and the
// destination, from the kernel's high-water mark (run once per process).
void runMemory(const Options& o) {
    cv::setNumThreads(std::stoi(o.threads.front()));
    const std::string type = o.types.front();
    const cv::Mat tex = makeTexture(o.texture, parseType(type));
    cv::Mat dst(kDst, tex.type());
    dst.setTo(0);
    const cv::Matx33d H = workload(o.workloads.front()[0], o.texture);
    std::vector<cv::Mat> cvLevels;
    int depth = 0; // Mipmap's: halvings down to 1x1
    for (int n = o.texture; n > 1; n = (n + 1) / 2) ++depth;
    const long before = statusKb("VmRSS:");
    if (o.memoryMethod == "mw_mipmap") {
        mw::Mipmap m(tex);
    } else if (o.memoryMethod == "cv_buildPyramid") {
        cv::buildPyramid(tex, cvLevels, depth);
    } else {
        const mw::Mipmap none(cv::Mat(1, 1, tex.type(), cv::Scalar::all(0)));
        const auto m = warpMethods({o.memoryMethod}, tex, none, H, dst);
        m[0].run();
    }
    const long peak = statusKb("VmHWM:");
    std::printf("{\"kind\": \"memory\", \"method\": \"%s\", \"workload\": \"%s\", \"type\": \"%s\", \"texture\": %d, "
                "\"source_bytes\": %zu, \"peak_above_kb\": %ld}\n",
                o.memoryMethod.c_str(), o.workloads.front().c_str(), type.c_str(), o.texture,
                tex.total() * tex.elemSize(), peak - before);
}

} // namespace

int main(int argc, char** argv) {
    try {
        const Options o = parse(argc, argv);
        if (o.mode == "info") info();
        else if (o.mode == "pyramid") runPyramid(o);
        else if (o.mode == "memory") runMemory(o);
        else if (o.mode == "matrices") printMatrices(o);
        else runWarps(o);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mipwarp_bench: %s\n", e.what());
        return 1;
    }
    return 0;
}
