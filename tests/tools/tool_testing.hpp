// Helpers of the tool tests: a fresh folder per test, deterministic images,
// and running a tool as a program.
#ifndef MIPWARP_TOOL_TESTING_HPP
#define MIPWARP_TOOL_TESTING_HPP

#include "tools.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace mipwarp_tools {

//! A fresh, empty folder for one test, removed afterwards.
class Scratch : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = std::filesystem::temp_directory_path() /
               ("mipwarp_tools_" + std::string(info->test_suite_name()) + "_" + info->name());
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }
    //! The names of the files in the folder, sorted.
    std::vector<std::string> listing() const {
        std::vector<std::string> names;
        for (const auto& e : std::filesystem::directory_iterator(dir_)) names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }
    std::filesystem::path dir_;
};

//! A smooth pattern with detail (so warps differ by filter) in any type, channel c offset.
inline cv::Mat pattern(cv::Size size, int type) {
    const int cn = CV_MAT_CN(type), depth = CV_MAT_DEPTH(type);
    const double top = depth == CV_8U ? 255.0 : depth == CV_16U ? 65535.0 : 1.0;
    cv::Mat m(size, CV_MAKETYPE(CV_64F, cn));
    for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x)
            for (int c = 0; c < cn; ++c)
                m.ptr<double>(y)[x * cn + c] =
                    top * (0.5 + 0.4 * std::sin(0.3 * x + 0.7 * c) * std::cos(0.23 * y - 0.5 * c));
    cv::Mat out;
    m.convertTo(out, depth);
    return out;
}

//! What a program printed and returned.
struct Outcome {
    int code;
    std::string out, err;
};

inline std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

//! Runs `program args` in `dir`, capturing both streams in files there.
inline Outcome run(const std::string& program, const std::string& args, const std::filesystem::path& dir) {
    const std::string out = (dir / "stdout.txt").string(), err = (dir / "stderr.txt").string();
    const int status = std::system((program + " " + args + " >" + out + " 2>" + err).c_str());
    Outcome r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
    std::filesystem::remove(out);
    std::filesystem::remove(err);
    return r;
}

//! The largest absolute difference of two images of one size and channel count.
inline double maxDifference(const cv::Mat& a, const cv::Mat& b) {
    cv::Mat fa, fb;
    a.convertTo(fa, CV_64F);
    b.convertTo(fb, CV_64F);
    return cv::norm(fa, fb, cv::NORM_INF);
}

} // namespace mipwarp_tools

#endif // MIPWARP_TOOL_TESTING_HPP
