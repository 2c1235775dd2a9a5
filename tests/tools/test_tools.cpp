// mipwarp_rectify and mipwarp_plane run as programs on small files of every
// kind; their outputs must be what the library gives when called directly.
#include "tool_testing.hpp"

namespace mipwarp_tools {
namespace {

using cv::mipwarp::Mipmap;
namespace io = cv::mipwarp::io;

const char* const kCorners = "6.5,4,40,9,37.5,30,3,26";

// What the rectify tool must write for `input` into `output` with kCorners and `options`.
cv::Mat expectedRectified(const std::string& input, const std::string& output,
                          const WarpOptions& options = WarpOptions()) {
    const Corners corners = parseCorners(kCorners);
    const cv::Size size = rectifiedSize(corners, readSource(input).pyramid.size());
    const Source source = readSource(input);
    return stored(warp(source, rectifyHomography(corners, size), size, options), source, output);
}

// A Source of a pyramid of 8-bit pixels without alpha.
Source source8(const Mipmap& pyramid) { return Source{pyramid, OIIO::TypeDesc::UINT8, CV_8U}; }

class Rectify : public Scratch {};

TEST_F(Rectify, KeepsTypeChannelsAndFormatOfEveryKindOfFile) {
    struct Case {
        const char* name;
        int type;
        OIIO::TypeDesc format;
        double tolerance; // the file's own quantisation of the tool's output
    };
    const Case cases[] = {{"page.png", CV_8UC3, OIIO::TypeDesc::UINT8, 0},
                          {"page16.tif", CV_16UC1, OIIO::TypeDesc::UINT16, 0},
                          {"page.exr", CV_32FC3, OIIO::TypeDesc::HALF, 1e-3},
                          // Filtered premultiplied, divided back for the file (stored).
                          {"rgba.png", CV_8UC4, OIIO::TypeDesc::UINT8, 0}};
    for (const Case& c : cases) {
        io::writeImage(path(c.name), pattern({44, 34}, c.type), c.format);
        const std::string out = path(std::string("out_") + c.name);
        const Outcome r = run(MIPWARP_RECTIFY, path(c.name) + " " + out + " --corners " + kCorners, dir_);
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_NE(r.out.find("homography"), std::string::npos);
        OIIO::TypeDesc format;
        const cv::Mat got = io::readImage(out, &format);
        const cv::Mat want = expectedRectified(path(c.name), out);
        EXPECT_EQ(format, c.format) << c.name;
        EXPECT_EQ(got.type(), c.type) << c.name;
        EXPECT_EQ(got.size(), cv::Size(35, 22)) << c.name; // the longer top edge, 34.7 pixels, and the page's shape
        EXPECT_LE(maxDifference(got, want), c.tolerance) << c.name;
    }
}

// The page's shape from its corners (Zhang and He): samples/demo.sh's letter page, photographed by a camera
// with its principal point at the centre of a 1000x950 photo, comes out 850:1100 (the Python twin's test,
// tests/python/test_tools_page_shape.py, holds the two to the same numbers).
TEST(PageShape, TheDemosLetterPageComesOutLetterShaped) {
    const Corners corners = parseCorners("298.5,121.5,815.5,185.5,900.5,865.5,181.5,814.5");
    EXPECT_NEAR(pageAspect(corners, {1000, 950}), 850.0 / 1100.0, 0.01 * 850.0 / 1100.0);
    EXPECT_EQ(rectifiedSize(corners, {1000, 950}, {850, 0}), cv::Size(850, 1099));
    EXPECT_EQ(rectifiedSize(corners, {1000, 950}), cv::Size(721, 932)); // the top edge, 519 px, is not shrunk
    // An exact parallelogram has no vanishing point: the ratio of its edges.
    const Corners affine = parseCorners("10,10,210,50,250,150,50,110");
    EXPECT_NEAR(pageAspect(affine, {400, 300}), std::hypot(200, 40) / std::hypot(40, 100), 1e-12);
}

TEST_F(Rectify, OptionsReachTheWarp) {
    io::writeImage(path("in.png"), pattern({44, 34}, CV_8UC3));
    std::ofstream(path("corners.json")) << "{\"corners\": [[6.5, 4], [40, 9], [37.5, 30], [3, 26]]}";
    const Outcome r = run(MIPWARP_RECTIFY,
                      path("in.png") + " " + path("out.tif") + " --corners " + path("corners.json") +
                          " --size 30x0 --filter ewa --border replicate --depth float",
                      dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    OIIO::TypeDesc format;
    const cv::Mat got = io::readImage(path("out.tif"), &format);
    EXPECT_EQ(format, OIIO::TypeDesc::FLOAT);
    const Corners corners = parseCorners(kCorners);
    const cv::Size size = rectifiedSize(corners, {44, 34}, {30, 0});
    EXPECT_EQ(size, cv::Size(30, 19));
    WarpOptions options;
    options.filter = parseFilter("ewa");
    options.border = cv::BORDER_REPLICATE;
    const Source source = readSource(path("in.png"));
    cv::Mat want = stored(warp(source, rectifyHomography(corners, size), size, options), source, path("out.tif"));
    want.convertTo(want, CV_32F, 1 / 255.0); // uint8 written as float is scaled to [0, 1]
    EXPECT_LE(maxDifference(got, want), 1e-6);
}

// A .tx whose levels 1 to 6 are given to maketx (--mipimage), each a constant
// far from the mean of the level below, so that a warp that reads them differs
// from one on a pyramid rebuilt from level 0.
TEST_F(Rectify, ReadsATxWithItsOwnLevels) {
    if (std::string(MIPWARP_MAKETX).find("NOTFOUND") != std::string::npos) GTEST_SKIP() << "no maketx";
    std::vector<cv::Mat> levels{pattern({64, 32}, CV_8UC3)};
    io::writeImage(path("level0.tif"), levels[0]);
    std::string args = path("level0.tif") + " -o " + path("in.tx");
    for (int k = 1; k <= 6; ++k) {
        levels.push_back(cv::Mat(std::max(32 >> k, 1), 64 >> k, CV_8UC3, cv::Scalar::all(30 * k)));
        io::writeImage(path("level" + std::to_string(k) + ".tif"), levels.back());
        args += " --mipimage " + path("level" + std::to_string(k) + ".tif");
    }
    ASSERT_EQ(run(MIPWARP_MAKETX, args, dir_).code, 0);
    const Outcome r = run(MIPWARP_RECTIFY,
                          path("in.tx") + " " + path("out.png") + " --corners 2,1,60,3,55,30,1,25 --size 7x4", dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("7 MIP levels"), std::string::npos) << r.out;
    const cv::Size size(7, 4); // an 8x shrink: 64 texels a pixel, read on level 1 or 2
    const cv::Matx33d M = rectifyHomography(parseCorners("2,1,60,3,55,30,1,25"), size);
    const cv::Mat got = io::readImage(path("out.png"));
    EXPECT_EQ(maxDifference(got, warp(source8(Mipmap::fromLevels(levels)), M, size, WarpOptions())), 0.0);
    // The given levels are 30..90, the rebuilt ones about 128.
    EXPECT_GT(maxDifference(got, warp(source8(Mipmap(levels[0])), M, size, WarpOptions())), 50.0);
}

TEST_F(Rectify, ErrorsAreOneLineWithAFailingCodeAndNoOutput) {
    io::writeImage(path("in.png"), pattern({44, 34}, CV_8UC3));
    std::ofstream(path("text.png")) << "not an image";
    const std::string good = std::string(" --corners ") + kCorners;
    const std::pair<std::string, std::string> cases[] = {
        {path("missing.png") + " " + path("out.png") + good, "no such file"},
        {path("in.png") + " " + path("out.png") + " --corners 1,2,3", "need 8 numbers"},
        {path("in.png") + " " + path("out.png") + " --corners 3,26,37.5,30,40,9,6.5,4", "clockwise"},
        {path("text.png") + " " + path("out.png") + good, "cannot read"},
        {path("in.png") + " " + path("nowhere/out.png") + good, "does not exist"},
        {path("in.png") + " " + path("out.png") + good + " --filter box", "unknown filter"},
        {path("in.png") + " " + path("out.png") + good + " --frobnicate", "frobnicate"},
    };
    for (const auto& c : cases) {
        const Outcome r = run(MIPWARP_RECTIFY, c.first, dir_);
        EXPECT_EQ(r.code, 1) << c.first;
        EXPECT_NE(r.err.find(c.second), std::string::npos) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
    EXPECT_EQ(listing(), (std::vector<std::string>{"in.png", "text.png"}));
}

TEST_F(Rectify, HelpDescribesEveryOption) {
    const Outcome r = run(MIPWARP_RECTIFY, "--help", dir_);
    EXPECT_EQ(r.code, 0);
    for (const char* option : {"--corners", "--size", "--filter", "--texels", "--border", "--depth"})
        EXPECT_NE(r.out.find(option), std::string::npos) << option;
}

TEST(RectifyHomography, MapsTheCornersToTheOutputsOuterCorners) {
    const Corners c = parseCorners(kCorners);
    const cv::Matx33d M = rectifyHomography(c, {34, 26});
    const cv::Point2d want[4] = {{-0.5, -0.5}, {33.5, -0.5}, {33.5, 25.5}, {-0.5, 25.5}};
    for (int i = 0; i < 4; ++i) {
        const cv::Vec3d p = M * cv::Vec3d(c[i].x, c[i].y, 1);
        EXPECT_NEAR(p[0] / p[2], want[i].x, 1e-9);
        EXPECT_NEAR(p[1] / p[2], want[i].y, 1e-9);
    }
}

// Ground straight ahead at horizontal distance d from the camera lands on row
// cy + f tan(atan(h / d) - pitch), in the middle column: the texture's centre
// (at d = h / tan(pitch)) on the image centre, the horizon (d -> infinity) on
// row cy - f tan(pitch), whatever the yaw.
TEST(GroundPlaneHomography, RowsFollowTheAngleBelowTheHorizon) {
    const cv::Size texture(128, 96), out(320, 200);
    GroundCamera cam;
    cam.height = 0.5, cam.pitch = 25, cam.yaw = 40, cam.fov = 70;
    const cv::Matx33d M = groundPlaneHomography(texture, out, cam);
    const double f = 160 / std::tan(35 * CV_PI / 180), cx = 159.5, cy = 99.5, p = 25 * CV_PI / 180;
    const double y = 40 * CV_PI / 180, ahead = 0.5 / std::tan(p);
    for (const double d : {0.2, ahead, 3.0, 1e9}) {
        // Texture pixels are 1/128 wide, v runs away from the camera, the centre is `ahead`.
        const cv::Vec3d q = M * cv::Vec3d(63.5 + (d - ahead) * std::sin(y) * 128,
                                          47.5 - (d - ahead) * std::cos(y) * 128, 1);
        EXPECT_GT(q[2], 0) << d; // in front of the camera
        EXPECT_NEAR(q[0] / q[2], cx, 1e-6) << d;
        EXPECT_NEAR(q[1] / q[2], cy + f * std::tan(std::atan(0.5 / d) - p), 1e-6) << d;
    }
}

// A one-texel checker shrunk 4x: half the light (188) by default for an 8-bit
// PNG (sRGB by its metadata), the mean of the codes (128) with
// --no-linear-light; a float file is linear already, and --linear-light on it
// is refused with the reason.
TEST_F(Rectify, FiltersSRGBCodesInLinearLightByDefault) {
    cv::Mat checker(64, 64, CV_8UC3, cv::Scalar::all(0));
    for (int y = 0; y < 64; ++y)
        for (int x = y & 1; x < 64; x += 2) checker.at<cv::Vec3b>(y, x) = cv::Vec3b(255, 255, 255);
    io::writeImage(path("in.png"), checker);
    const std::string args = path("in.png") + " " + path("out.png") +
                             " --corners -0.5,-0.5,63.5,-0.5,63.5,63.5,-0.5,63.5 --size 16x16 --border wrap --overwrite";
    for (const auto& [flag, grey, says] :
         {std::tuple<std::string, double, std::string>{"", 188, "light   linear light (the file says "},
          std::tuple<std::string, double, std::string>{" --no-linear-light", 128, "light   sRGB codes averaged as they are"}}) {
        const Outcome r = run(MIPWARP_RECTIFY, args + flag, dir_);
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_NE(r.out.find(says), std::string::npos) << r.out;
        EXPECT_LE(maxDifference(io::readImage(path("out.png")), cv::Mat(16, 16, CV_8UC3, cv::Scalar::all(grey))), 1.0)
            << flag;
    }
    cv::Mat light;
    checker.convertTo(light, CV_32F, 1 / 255.0);
    io::writeImage(path("in.exr"), light);
    const std::string exr = path("in.exr") + " " + path("out.exr") + " --corners -0.5,-0.5,63.5,-0.5,63.5,63.5,-0.5,63.5";
    Outcome r = run(MIPWARP_RECTIFY, exr, dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("light   as stored: its pixels are floats, linear light already"), std::string::npos) << r.out;
    r = run(MIPWARP_RECTIFY, exr + " --overwrite --linear-light", dir_);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("--linear-light decodes sRGB codes"), std::string::npos) << r.err;
    r = run(MIPWARP_RECTIFY, args + " --linear-light --no-linear-light", dir_);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("contradict"), std::string::npos) << r.err;
}

class Plane : public Scratch {};

TEST_F(Plane, MontageHoldsEveryFilterAsTheLibraryRendersIt) {
    io::writeImage(path("tex.png"), pattern({32, 32}, CV_8UC3));
    const Outcome r = run(MIPWARP_PLANE,
                      path("tex.png") + " " + path("one.png") + " --size 80x50 --height 0.3 --pitch 15 --yaw 10",
                      dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    GroundCamera cam;
    cam.height = 0.3, cam.pitch = 15, cam.yaw = 10;
    const Source texture = readSource(path("tex.png"));
    const cv::Matx33d M = groundPlaneHomography({32, 32}, {80, 50}, cam);
    WarpOptions options;
    options.border = cv::BORDER_WRAP;
    EXPECT_EQ(maxDifference(io::readImage(path("one.png")),
                            stored(warp(texture, M, {80, 50}, options), texture, path("one.png"))),
              0.0);

    const Outcome all = run(MIPWARP_PLANE,
                        path("tex.png") + " " + path("all.exr") + " --size 80x50 --height 0.3 --pitch 15 --yaw 10 "
                                                                  "--filter all --depth half",
                        dir_);
    ASSERT_EQ(all.code, 0) << all.err;
    OIIO::TypeDesc format;
    const cv::Mat montage = io::readImage(path("all.exr"), &format);
    EXPECT_EQ(format, OIIO::TypeDesc::HALF);
    ASSERT_EQ(montage.size(), cv::Size(4 * 80, 50));
    for (size_t i = 0; i < filters().size(); ++i) {
        options.filter = filters()[i];
        cv::Mat want;
        stored(warp(texture, M, {80, 50}, options), texture, path("all.exr")).convertTo(want, CV_32F, 1 / 255.0);
        // Below the label, the panel is the filter's own rendering.
        const cv::Rect below(0, 25, 80, 25);
        EXPECT_LE(maxDifference(montage.colRange(80 * (int)i, 80 * (int)(i + 1))(below), want(below)), 1e-3)
            << filters()[i].name;
    }
}

TEST_F(Plane, RejectsABadCamera) {
    io::writeImage(path("tex.png"), pattern({8, 8}, CV_8UC1));
    const Outcome r = run(MIPWARP_PLANE, path("tex.png") + " " + path("out.png") + " --fov 200", dir_);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("field of view"), std::string::npos) << r.err;
    EXPECT_EQ(listing(), std::vector<std::string>{"tex.png"});
}

} // namespace
} // namespace mipwarp_tools
