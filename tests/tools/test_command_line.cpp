// The tools' command lines as a user meets them: --help with every option's
// default and an example, --version, and fisheye_rectify's --help.
#include "tool_testing.hpp"

namespace mipwarp_tools {
namespace {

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

// fisheye_rectify once took --help for its output folder and ran the whole comparison.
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
