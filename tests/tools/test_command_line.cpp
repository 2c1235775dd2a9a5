// The tools' command lines as a user meets them: --help with every option's
// default and an example, --version, and fisheye_rectify's --help.
#include "tool_testing.hpp"

namespace mipwarp_tools {
namespace {

namespace io = cv::mipwarp::io;

class CommandLine : public Scratch {};

//! The help line of `option`, or "" if the help has none.
std::string helpLine(const std::string& help, const std::string& option) {
    std::stringstream in(help);
    for (std::string line; std::getline(in, line);)
        if (line.find("    " + option + " ") == 0) return line;
    return "";
}

TEST_F(CommandLine, HelpShowsEveryDefaultAndAnExample) {
    struct Case {
        const char* program;
        const char* name;
        std::vector<std::pair<std::string, std::string>> defaults; // option, its default
    };
    const std::vector<std::pair<std::string, std::string>> common = {
        {"--filter", "gaussian"}, {"--texels", "32"}, {"--depth", "same"}};
    const Case cases[] = {
        {MIPWARP_RECTIFY, "mipwarp_rectify", {{"--border", "constant"}, {"--border-value", "0"}}},
        {MIPWARP_PLANE, "mipwarp_plane",
         {{"--size", "640x400"}, {"--height", "0.25"}, {"--pitch", "20"}, {"--yaw", "30"}, {"--fov", "60"}}},
    };
    for (const Case& c : cases) {
        const Outcome r = run(c.program, "--help", dir_);
        EXPECT_EQ(r.code, 0) << c.name;
        std::vector<std::pair<std::string, std::string>> defaults = common;
        defaults.insert(defaults.end(), c.defaults.begin(), c.defaults.end());
        for (const auto& d : defaults)
            EXPECT_NE(helpLine(r.out, d.first).find("(default: " + d.second + ")"), std::string::npos)
                << c.name << " " << d.first << ":\n" << r.out;
        EXPECT_NE(r.out.find(std::string("Example:\n  ") + c.name + " "), std::string::npos) << r.out;
    }
}

TEST_F(CommandLine, VersionNamesTheToolAndTheProjectVersion) {
    for (const auto& tool : {std::make_pair(MIPWARP_RECTIFY, "mipwarp_rectify"),
                             std::make_pair(MIPWARP_PLANE, "mipwarp_plane"),
                             std::make_pair(MIPWARP_FISHEYE, "fisheye_rectify")}) {
        const Outcome r = run(tool.first, "--version", dir_);
        EXPECT_EQ(r.code, 0) << tool.second;
        EXPECT_EQ(r.out, std::string(tool.second) + " " + MIPWARP_VERSION + "\n");
    }
}

// The example of --help (as the README's and the Python twin's) once had
// --height 40: every footprint covered many squares of the texture, and every
// panel was a flat grey. On a checker of 16-texel squares the lower half of the
// gaussian panel must hold the checker's spread of grey levels.
TEST_F(CommandLine, ThePlaneExampleShowsAPlane) {
    const Outcome help = run(MIPWARP_PLANE, "--help", dir_);
    const std::string lead = "Example:\n  mipwarp_plane ";
    const size_t at = help.out.find(lead);
    ASSERT_NE(at, std::string::npos) << help.out;
    std::stringstream example(help.out.substr(at + lead.size(), help.out.find('\n', at + lead.size()) - at - lead.size()));
    std::vector<std::string> words;
    for (std::string word; example >> word;) words.push_back(word);
    std::string args;
    int width = 0;
    for (size_t i = 0; i < words.size(); ++i) {
        if (i > 0 && words[i - 1] == "--size") width = std::stoi(words[i]);
        const bool file = words[i].size() > 4 && words[i].substr(words[i].size() - 4) == ".png";
        args += (file ? path(words[i]) : words[i]) + " ";
    }
    cv::Mat checker(128, 128, CV_8UC3);
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 128; ++x) checker.at<cv::Vec3b>(y, x) = cv::Vec3b::all((x / 16 + y / 16) % 2 * 255);
    cv::mipwarp::io::writeImage(path("texture.png"), checker);
    const Outcome r = run(MIPWARP_PLANE, args, dir_);
    ASSERT_EQ(r.code, 0) << args << r.err;
    const cv::Mat plane = cv::mipwarp::io::readImage(path("plane.png"));
    ASSERT_GT(width, 0);
    cv::Scalar mean, deviation;
    cv::meanStdDev(plane(cv::Rect(0, plane.rows / 2, width, plane.rows - plane.rows / 2)), mean, deviation);
    EXPECT_GT(deviation[0], 40) << args; // a checker's grey levels spread: 0 to 255, std 127
}

// fisheye_rectify once took --help for its output folder and ran the whole comparison.
// What a new user met (issue 32), each now one line in the tools' words, the same as the Python twins'
// (tests/python/test_tools_frictions.py): the size's limit stated, the texel budget's range instead of
// OpenCV's check text, a yaw out of range refused in both twins.
TEST_F(CommandLine, BadValuesAreRefusedInOneLineSayingWhatIsAllowed) {
    io::writeImage(path("in.png"), pattern({32, 24}, CV_8UC3));
    const std::pair<std::string, std::string> cases[] = {
        {MIPWARP_RECTIFY " in.png out.png --corners 1,1,30,2,29,20,2,21 --size 100000x100000",
         "mipwarp_rectify: error: bad size '100000x100000': each side may be at most 65536\n"},
        {MIPWARP_PLANE " in.png out.png --texels 2000",
         "mipwarp_plane: error: --texels 2000: the texel budget must be in [1, 1024]\n"},
        {MIPWARP_PLANE " in.png out.png --yaw 1e308", "mipwarp_plane: error: the yaw must be in [-360, 360] degrees\n"},
    };
    for (const auto& [command, message] : cases) {
        const Outcome r = run("cd " + dir_.string() + " && " + command, "", dir_);
        EXPECT_EQ(r.code, 1) << command;
        EXPECT_EQ(r.err, message);
    }
    EXPECT_EQ(listing(), std::vector<std::string>{"in.png"});
}

TEST_F(CommandLine, FisheyeHelpPrintsHelpAndUnknownOptionsFail) {
    const Outcome help = run(MIPWARP_FISHEYE, "--help", dir_);
    EXPECT_EQ(help.code, 0);
    EXPECT_NE(help.out.find("Usage: fisheye_rectify [OUTPUT_FOLDER]"), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("Example:\n  "), std::string::npos) << help.out;
    EXPECT_EQ(help.out.find("PSNR"), std::string::npos) << help.out; // it did not run
    const Outcome bad = run(MIPWARP_FISHEYE, "--frobnicate", dir_);
    EXPECT_EQ(bad.code, 1);
    EXPECT_NE(bad.err.find("unknown argument '--frobnicate'"), std::string::npos) << bad.err;
    EXPECT_EQ(listing(), std::vector<std::string>{}); // nothing written
}

} // namespace
} // namespace mipwarp_tools
