// mipwarp_bench: mipwarp beside OpenCV's own warps and pyramid, from the same
// OpenCV build, in one process, with the same thread count for both.
//
// Every measurement is a median over repetitions after a warm-up, and the
// methods of one (workload, type, threads) cell run interleaved, one call of
// each per round, so that the load of a shared machine falls on all of them
// alike and the ratios stay meaningful when the absolute times do not. The
// workloads are those of bench/workloads.hpp; a call of workload (c) warps its
// 200 matrices, one of (t) its 1000, and the times printed are per warp.
//
//   mipwarp_bench [--texture N] [--workloads a,b,c,d,e,t] [--types 8UC1,8UC3,8UC4,32FC1]
//                 [--threads 1,2] [--methods cv_linear,...,mw_gauss32] [--reps R] [--warmup W] [--count N]
//   mipwarp_bench --pyramid [--texture N] [--types ...] [--threads ...] [--reps R]
//   mipwarp_bench --memory METHOD [--texture N] [--workloads a] [--types 8UC3]
//   mipwarp_bench --info
//   mipwarp_bench --matrices [--texture N] [--workloads ...]   (for bench_python.py)
//
// Output: one JSON object per line, for bench/run_perf.py.
#include <opencv2/mipwarp.hpp>

#include <opencv2/core/utility.hpp>

#include "kernel_builds.hpp" // the kernels' build this CPU runs
#include "workloads.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace mw = cv::mipwarp;

namespace {

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    for (std::string item; std::getline(in, item, ',');)
        if (!item.empty()) out.push_back(item);
    return out;
}

int parseType(const std::string& t) {
    if (t == "8UC1") return CV_8UC1;
    if (t == "8UC3") return CV_8UC3;
    if (t == "8UC4") return CV_8UC4;
    if (t == "32FC1") return CV_32FC1;
    if (t == "32FC3") return CV_32FC3;
    throw std::runtime_error("unknown type " + t);
}

struct Method {
    std::string name;
    std::function<void()> run;
};

// The methods that fill `dst` from `tex` under each of the workload's
// matrices in turn. mw_* run the one-shot entry point (pyramid included in
// every warp) unless they end in "_pre", which warp a Mipmap built beforehand.
std::vector<Method> warpMethods(const std::vector<std::string>& names, const cv::Mat& tex, const mw::Mipmap& pyr,
                                const bench::Workload& w, cv::Mat& dst) {
    std::vector<Method> out;
    const int inv = cv::WARP_INVERSE_MAP;
    const int border = cv::BORDER_REPLICATE;
    for (const std::string& name : names) {
        std::function<void()> f;
        const auto cvWarp = [&, inv, border](int interp) {
            return [&, interp, inv, border] {
                for (const cv::Matx33d& H : w.H) cv::warpPerspective(tex, dst, H, w.dst, interp | inv, border);
            };
        };
        const auto mwWarp = [&, inv, border](int filter, int texels, bool prebuilt, bool linearLight) {
            mw::WarpParams p;
            p.filter = filter;
            p.texels = texels;
            p.linearLight = linearLight;
            if (prebuilt)
                return std::function<void()>([&, p, inv, border] {
                    for (const cv::Matx33d& H : w.H)
                        mw::warpPerspective(pyr, dst, H, w.dst, cv::INTER_LINEAR | inv, border, {}, p);
                });
            return std::function<void()>([&, p, inv, border] {
                for (const cv::Matx33d& H : w.H)
                    mw::warpPerspective(tex, dst, H, w.dst, cv::INTER_LINEAR | inv, border, {}, p);
            });
        };
        // A method's suffixes: _lin in linear light (WarpParams::linearLight), then _pre on a prebuilt pyramid.
        const auto endsWith = [](const std::string& s, const char* tail) {
            const size_t n = std::strlen(tail);
            return s.size() > n && s.compare(s.size() - n, n, tail) == 0;
        };
        const bool pre = endsWith(name, "_pre");
        std::string base = pre ? name.substr(0, name.size() - 4) : name;
        const bool lin = endsWith(base, "_lin");
        if (lin) base.resize(base.size() - 4);
        if (base == "cv_nearest") f = cvWarp(cv::INTER_NEAREST);
        else if (base == "cv_linear") f = cvWarp(cv::INTER_LINEAR);
        else if (base == "cv_cubic") f = cvWarp(cv::INTER_CUBIC);
        else if (base == "cv_lanczos4") f = cvWarp(cv::INTER_LANCZOS4);
        else if (base.rfind("mw_gauss", 0) == 0) f = mwWarp(mw::FILTER_GAUSSIAN, std::stoi(base.substr(8)), pre, lin);
        else if (base == "mw_trilinear") f = mwWarp(mw::FILTER_TRILINEAR, 32, pre, lin);
        else if (base == "mw_ewa") f = mwWarp(mw::FILTER_EWA, 32, pre, lin);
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

// Runs the methods interleaved and prints one JSON line per method; a call
// of a method runs `calls` warps, and the times are per warp.
void measure(const std::vector<Method>& methods, int warmup, int reps, const std::string& cell, int calls = 1) {
    std::vector<std::vector<double>> times(methods.size()), cpu(methods.size());
    for (int r = 0; r < warmup + reps; ++r)
        for (size_t m = 0; m < methods.size(); ++m) {
            const Timing t = seconds(methods[m].run);
            if (r < warmup) continue;
            times[m].push_back(t.wall / calls);
            cpu[m].push_back(t.cpu / calls);
        }
    for (size_t m = 0; m < methods.size(); ++m) {
        const auto& t = times[m];
        std::printf("{%s, \"method\": \"%s\", \"median_ms\": %.6f, \"min_ms\": %.6f, \"max_ms\": %.6f, "
                    "\"cpu_ms\": %.6f, \"reps\": %d, \"warps_per_call\": %d}\n",
                    cell.c_str(), methods[m].name.c_str(), 1e3 * median(t), 1e3 * *std::min_element(t.begin(), t.end()),
                    1e3 * *std::max_element(t.begin(), t.end()), 1e3 * median(cpu[m]), reps, calls);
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
    size_t count = 0; //!< warps of a workload's first `count` matrices only (0: all), for callgrind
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
        else if (a == "--count") o.count = std::stoul(next());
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

// The kernels' code path of this CPU, named in every report: the dispatcher's choice.
const char* kernelPath() { return mw::chooseKernels().name; }

void info() {
    const std::string b = cv::getBuildInformation();
    std::string framework = "?";
    const size_t at = b.find("Parallel framework:");
    if (at != std::string::npos) {
        const size_t from = b.find_first_not_of(' ', at + 19);
        framework = b.substr(from, b.find('\n', from) - from);
    }
    std::printf("{\"opencv\": \"%s\", \"parallel_framework\": \"%s\", \"default_threads\": %d, "
                "\"kernels\": \"%s\"",
                CV_VERSION, framework.c_str(), cv::getNumThreads(), kernelPath());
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
    for (const std::string& name : o.workloads) {
        const bench::Workload w = bench::workload(name[0], o.texture);
        std::printf("{\"kind\": \"matrix\", \"workload\": \"%s\", \"texture\": %d, \"dsize\": [%d, %d], \"M\": [",
                    name.c_str(), w.texture, w.dst.width, w.dst.height);
        for (size_t k = 0; k < w.H.size(); ++k) {
            std::printf("%s[", k ? ", " : "");
            for (int i = 0; i < 9; ++i) std::printf("%s%.17g", i ? ", " : "", w.H[k].val[i]);
            std::printf("]");
        }
        std::printf("]}\n");
    }
}

void runWarps(const Options& o) {
    for (const std::string& type : o.types) {
        cv::Mat tex;
        std::optional<mw::Mipmap> pyr;
        for (const std::string& name : o.workloads) {
            bench::Workload w = bench::workload(name[0], o.texture);
            if (o.count > 0 && w.H.size() > o.count) w.H.resize(o.count);
            if (tex.rows != w.texture) {
                tex = bench::makeTexture(w.texture, parseType(type));
                pyr.emplace(tex);
            }
            const auto range = bench::scaleRange(w);
            for (const std::string& t : o.threads) {
                cv::setNumThreads(std::stoi(t));
                cv::Mat dst(w.dst, tex.type());
                const auto methods = warpMethods(o.methods, tex, *pyr, w, dst);
                char cell[320];
                std::snprintf(cell, sizeof cell,
                              "\"kind\": \"warp\", \"workload\": \"%s\", \"type\": \"%s\", \"threads\": %s, "
                              "\"texture\": %d, \"dst\": [%d, %d], \"scale_lo\": %.2f, \"scale_hi\": %.2f, "
                              "\"kernels\": \"%s\"",
                              name.c_str(), type.c_str(), t.c_str(), w.texture, w.dst.width, w.dst.height,
                              range.first, range.second, kernelPath());
                measure(methods, o.warmup, o.reps, cell, (int)w.H.size());
            }
        }
    }
}

// The pyramid build against cv::buildPyramid to the same depth (down to 1x1)
// and against one read of the source (cv::countNonZero of its bytes), the
// bound of any pyramid.
void runPyramid(const Options& o) {
    volatile int sink = 0;
    for (const std::string& type : o.types) {
        const cv::Mat tex = bench::makeTexture(o.texture, parseType(type));
        const int depth = mw::Mipmap(tex).levels() - 1;
        std::vector<cv::Mat> cvLevels;
        const cv::Mat bytes(tex.rows, tex.cols * (int)tex.elemSize(), CV_8UC1, tex.data, tex.step);
        for (const std::string& t : o.threads) {
            cv::setNumThreads(std::stoi(t));
            const std::vector<Method> methods = {
                {"mw_mipmap", [&] { mw::Mipmap m(tex); }},
                {"cv_buildPyramid", [&] { cv::buildPyramid(tex, cvLevels, depth); }},
                // The source's bytes read once (a vectorised count), what any pyramid costs at
                // least: level 1 reads all of it.
                {"read_once", [&] { sink = sink + cv::countNonZero(bytes); }},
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
    const bench::Workload w = bench::workload(o.workloads.front()[0], o.texture);
    const cv::Mat tex = bench::makeTexture(w.texture, parseType(type));
    cv::Mat dst(w.dst, tex.type());
    dst.setTo(0);
    std::vector<cv::Mat> cvLevels;
    int depth = 0; // Mipmap's: halvings down to 1x1
    for (int n = w.texture; n > 1; n = (n + 1) / 2) ++depth;
    const long before = statusKb("VmRSS:");
    if (o.memoryMethod == "mw_mipmap") {
        mw::Mipmap m(tex);
    } else if (o.memoryMethod == "cv_buildPyramid") {
        cv::buildPyramid(tex, cvLevels, depth);
    } else {
        const mw::Mipmap none(cv::Mat(1, 1, tex.type(), cv::Scalar::all(0)));
        const auto m = warpMethods({o.memoryMethod}, tex, none, w, dst);
        m[0].run();
    }
    const long peak = statusKb("VmHWM:");
    std::printf("{\"kind\": \"memory\", \"method\": \"%s\", \"workload\": \"%s\", \"type\": \"%s\", \"texture\": %d, "
                "\"source_bytes\": %zu, \"peak_above_kb\": %ld}\n",
                o.memoryMethod.c_str(), o.workloads.front().c_str(), type.c_str(), w.texture,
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
