// The OpenImageIO bridge and Mipmap::fromLevels.
#include "tool_testing.hpp"

namespace mipwarp_tools {
namespace {

using cv::mipwarp::Mipmap;
namespace io = cv::mipwarp::io;

std::vector<cv::Mat> levelsOf(const Mipmap& m) {
    std::vector<cv::Mat> out;
    for (int k = 0; k < m.levels(); ++k) out.push_back(m.level(k));
    return out;
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const cv::Exception& e) {
        return e.err;
    }
    return "";
}

TEST(MipmapFromLevels, SharesTheLevelsAndWarpsLikeTheBuiltPyramid) {
    const cv::Mat src = pattern({37, 20}, CV_8UC3);
    const Mipmap built(src);
    const Mipmap given = Mipmap::fromLevels(levelsOf(built));
    ASSERT_EQ(given.levels(), built.levels());
    for (int k = 0; k < built.levels(); ++k) EXPECT_EQ(given.level(k).data, built.level(k).data);
    const cv::Matx33d M(0.4, 0.1, 3, -0.05, 0.5, 2, 0.001, 0.002, 1);
    cv::Mat a, b;
    cv::mipwarp::warpPerspective(built, a, M, {20, 12});
    cv::mipwarp::warpPerspective(given, b, M, {20, 12});
    EXPECT_EQ(maxDifference(a, b), 0.0);
}

TEST(MipmapFromLevels, RejectsLevelsThatDoNotHalveRoundingUp) {
    std::vector<cv::Mat> levels = levelsOf(Mipmap(pattern({13, 7}, CV_8UC1)));
    levels[1] = cv::Mat(3, 6, CV_8UC1, cv::Scalar(0)); // maketx's 13x7 -> 6x3
    EXPECT_NE(errorOf([&] { Mipmap::fromLevels(levels); }).find("level 1 is 6x3 but must be 7x4"), std::string::npos);
}

TEST(MipmapFromLevels, RejectsMixedTypesATruncatedTopAndLevelsAfterIt) {
    std::vector<cv::Mat> levels = levelsOf(Mipmap(pattern({8, 8}, CV_16UC2)));
    std::vector<cv::Mat> mixed = levels;
    mixed[2].convertTo(mixed[2], CV_32F);
    EXPECT_NE(errorOf([&] { Mipmap::fromLevels(mixed); }).find("level 2 has type CV_32FC2"), std::string::npos);
    const std::vector<cv::Mat> truncated(levels.begin(), levels.end() - 1);
    EXPECT_NE(errorOf([&] { Mipmap::fromLevels(truncated); }).find("must end at 1x1"), std::string::npos);
    std::vector<cv::Mat> extra = levels;
    extra.push_back(levels.back());
    EXPECT_NE(errorOf([&] { Mipmap::fromLevels(extra); }).find("more levels follow it"), std::string::npos);
    EXPECT_NE(errorOf([&] { Mipmap::fromLevels({}); }).find("empty"), std::string::npos);
}

TEST(Bridge, ViewsShareMemoryBothWays) {
    cv::Mat big = pattern({20, 10}, CV_16UC3);
    const cv::Mat roi = big(cv::Rect(3, 2, 9, 5));
    OIIO::ImageBuf buf = io::asImageBuf(roi);
    EXPECT_EQ(buf.localpixels(), (void*)roi.data);
    EXPECT_EQ(buf.spec().width, 9);
    EXPECT_EQ(buf.spec().nchannels, 3);
    EXPECT_EQ(buf.spec().format, OIIO::TypeDesc::UINT16);
    EXPECT_EQ(buf.scanline_stride(), (OIIO::stride_t)big.step[0]);
    EXPECT_EQ(buf.getchannel(4, 1, 0, 2), roi.at<cv::Vec3w>(1, 4)[2] / 65535.f);

    OIIO::ImageBuf own(OIIO::ImageSpec(7, 4, 2, OIIO::TypeDesc::FLOAT));
    cv::Mat view = io::asMat(own);
    EXPECT_EQ((void*)view.data, own.localpixels());
    EXPECT_EQ(view.type(), CV_32FC2);
    view.at<cv::Vec2f>(3, 6) = cv::Vec2f(0.25f, 0.75f);
    EXPECT_EQ(own.getchannel(6, 3, 0, 1), 0.75f);
}

class BridgeFiles : public Scratch {};

TEST_F(BridgeFiles, RoundTripsKeepTypeChannelsAndFormat) {
    struct Case {
        const char* name;
        int type;
        OIIO::TypeDesc format;
        double tolerance;
    };
    const Case cases[] = {{"grey.png", CV_8UC1, OIIO::TypeDesc::UINT8, 0},
                          {"rgb.png", CV_8UC3, OIIO::TypeDesc::UINT8, 0},
                          {"deep.tif", CV_16UC3, OIIO::TypeDesc::UINT16, 0},
                          {"float.exr", CV_32FC3, OIIO::TypeDesc::FLOAT, 0},
                          {"half.exr", CV_32FC4, OIIO::TypeDesc::HALF, 1e-3}};
    for (const Case& c : cases) {
        const cv::Mat image = pattern({11, 6}, c.type);
        io::writeImage(path(c.name), image, c.format);
        OIIO::TypeDesc format;
        const cv::Mat back = io::readImage(path(c.name), &format);
        EXPECT_EQ(back.type(), c.type) << c.name;
        EXPECT_EQ(format, c.format) << c.name;
        EXPECT_LE(maxDifference(back, image), c.tolerance) << c.name;
    }
}

TEST_F(BridgeFiles, OpaqueRgbaPngRoundTripsExactly) {
    cv::Mat image = pattern({9, 5}, CV_8UC4);
    cv::Mat alpha(image.size(), CV_8UC1, cv::Scalar(255));
    cv::insertChannel(alpha, image, 3);
    io::writeImage(path("rgba.png"), image);
    const cv::Mat back = io::readImage(path("rgba.png"));
    EXPECT_EQ(back.type(), CV_8UC4);
    EXPECT_EQ(maxDifference(back, image), 0.0);
}

TEST_F(BridgeFiles, FailuresSayWhyAndLeaveNoFile) {
    EXPECT_NE(errorOf([&] { io::readImage(path("missing.png")); }).find("no such file"), std::string::npos);
    std::ofstream(path("text.png")) << "not an image";
    EXPECT_NE(errorOf([&] { io::readImage(path("text.png")); }).find("cannot read"), std::string::npos);
    const cv::Mat image = pattern({4, 4}, CV_8UC3);
    EXPECT_NE(errorOf([&] { io::writeImage(path("no/such/folder/x.png"), image); }).find("does not exist"),
              std::string::npos);
    EXPECT_NE(errorOf([&] { io::writeImage(path("x.unknownformat"), image); }).find("cannot write"),
              std::string::npos);
    EXPECT_EQ(listing(), std::vector<std::string>{"text.png"});
}

class BridgeTx : public Scratch {
protected:
    void SetUp() override {
        Scratch::SetUp();
        if (std::string(MIPWARP_MAKETX).find("NOTFOUND") != std::string::npos) GTEST_SKIP() << "no maketx";
    }
    std::string maketx(const cv::Mat& image, const std::string& name, const std::string& options = "") {
        io::writeImage(path(name + ".tif"), image);
        const Outcome r = run(MIPWARP_MAKETX, options + " " + path(name + ".tif") + " -o " + path(name + ".tx"), dir_);
        EXPECT_EQ(r.code, 0) << r.err;
        return path(name + ".tx");
    }
};

TEST_F(BridgeTx, ReadsTheFilesOwnLevels) {
    const cv::Mat image = pattern({64, 32}, CV_8UC3);
    const std::string tx = maketx(image, "tex");
    EXPECT_EQ(io::mipLevels(tx), 7);
    const Mipmap fromFile = io::readMipmap(tx);
    const Mipmap built(image);
    ASSERT_EQ(fromFile.levels(), built.levels());
    for (int k = 0; k < built.levels(); ++k) {
        ASSERT_EQ(fromFile.level(k).size(), built.level(k).size());
        // maketx's box filter rounds differently from ours by at most one step.
        EXPECT_LE(maxDifference(fromFile.level(k), built.level(k)), 1.0) << "level " << k;
    }
    OIIO::ImageBuf level3(tx, 0, 3);
    level3.read(0, 3, true, OIIO::TypeDesc::UINT8);
    EXPECT_EQ(maxDifference(io::asMat(level3), fromFile.level(3)), 0.0);
}

TEST_F(BridgeTx, RejectsLevelsRoundedDownWithTheWayOut) {
    const std::string tx = maketx(pattern({13, 7}, CV_8UC1), "odd");
    const std::string err = errorOf([&] { io::readMipmap(tx); });
    EXPECT_NE(err.find("level 1 is 6x3 where mipwarp needs 7x4"), std::string::npos) << err;
    EXPECT_NE(err.find("maketx --resize"), std::string::npos) << err;
    const Mipmap resized = io::readMipmap(maketx(pattern({13, 7}, CV_8UC1), "resized", "--resize"));
    EXPECT_EQ(resized.size(), cv::Size(16, 8));
}

} // namespace
} // namespace mipwarp_tools
