// Images with alpha in mipwarp_rectify: colour filtered premultiplied and
// divided back (as the Python twins do, bit for bit; tests/python/test_tools_alpha.py
// runs both), so an identity warp returns its input and a half-transparent
// edge keeps the colour of its visible side.
#include "tool_testing.hpp"

#include <OpenImageIO/imageio.h>

namespace mipwarp_tools {
namespace {

//! Writes the values as the file stores them (colour unassociated in a PNG): OpenImageIO, told so.
void writeRaw(const std::string& path, const cv::Mat& image, OIIO::TypeDesc format) {
    OIIO::ImageSpec spec(image.cols, image.rows, image.channels(), format);
    spec.attribute("oiio:UnassociatedAlpha", 1);
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out && out->open(path, spec) &&
                out->write_image(cv::mipwarp::io::formatOf(image.depth()), image.data) && out->close());
}

//! The values as the file stores them, in `type`: OpenImageIO, told not to premultiply.
cv::Mat readRaw(const std::string& path, int type) {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    cv::Mat m;
    if (!in) return m;
    m.create(in->spec().height, in->spec().width, type);
    if (!in->read_image(0, 0, 0, m.channels(), cv::mipwarp::io::formatOf(m.depth()), m.data)) m.release();
    return m;
}

//! Random colour under random alpha, with alpha 0 (a column) and opaque (a row) among it.
cv::Mat rgba(cv::Size size, int depth, uint64 seed = 1) {
    const double top = topOf(depth);
    cv::Mat m(size, CV_MAKETYPE(depth, 4));
    cv::RNG rng(seed);
    if (depth == CV_32F)
        rng.fill(m, cv::RNG::UNIFORM, 0.0, 1.0);
    else
        rng.fill(m, cv::RNG::UNIFORM, 0.0, top + 1);
    std::vector<cv::Mat> ch;
    cv::split(m, ch);
    ch[3].row(5).setTo(top);
    ch[3].col(3).setTo(0);
    cv::merge(ch, m);
    return m;
}

std::string identityCorners(cv::Size s) {
    return cv::format(" --corners -0.5,-0.5,%g,-0.5,%g,%g,-0.5,%g --size %dx%d", s.width - 0.5, s.width - 0.5,
                      s.height - 0.5, s.height - 0.5, s.width, s.height);
}

class Alpha : public Scratch {};

TEST_F(Alpha, AnIdentityRectifyReturnsEveryVisiblePixelBitForBit) {
    struct Case {
        const char* name;
        int depth;
        OIIO::TypeDesc format;
    };
    const Case cases[] = {{"in.png", CV_8U, OIIO::TypeDesc::UINT8},
                          {"in16.png", CV_16U, OIIO::TypeDesc::UINT16},
                          {"in.tif", CV_8U, OIIO::TypeDesc::UINT8}};
    const cv::Size size(32, 24);
    for (const Case& c : cases) {
        const cv::Mat image = rgba(size, c.depth);
        writeRaw(path(c.name), image, c.format);
        for (const Filter& f : filters()) {
            const std::string out = path(std::string("out_") + f.name + c.name);
            const Outcome r =
                run(MIPWARP_RECTIFY, path(c.name) + " " + out + identityCorners(size) + " --filter " + f.name, dir_);
            ASSERT_EQ(r.code, 0) << r.err;
            const cv::Mat got = readRaw(out, image.type());
            ASSERT_FALSE(got.empty()) << out;
            cv::Mat alpha, invisible, wrong;
            cv::extractChannel(image, alpha, 3);
            invisible = alpha == 0;
            ASSERT_GE(cv::countNonZero(invisible), size.height);
            // Alpha everywhere; colour where alpha is above 0; premultiplied,
            // colour under alpha 0 is 0, as OpenImageIO's unpremult and ImageMagick leave it.
            cv::Mat want = image.clone();
            want.setTo(0, invisible);
            cv::compare(got.reshape(1), want.reshape(1), wrong, cv::CMP_NE);
            EXPECT_EQ(cv::countNonZero(wrong), 0) << c.name << " " << f.name;
        }
    }
}

TEST_F(Alpha, AnIdentityRectifyOfAPremultipliedExrReturnsItAsItIs) {
    // OpenEXR stores colour premultiplied: the tools filter it as it is, and write it so.
    cv::Mat image = rgba({32, 24}, CV_32F);
    for (int y = 0; y < image.rows; ++y)
        for (int x = 0; x < image.cols; ++x) {
            cv::Vec4f& p = image.at<cv::Vec4f>(y, x);
            p = cv::Vec4f(p[0] * p[3], p[1] * p[3], p[2] * p[3], p[3]);
        }
    writeRaw(path("in.exr"), image, OIIO::TypeDesc::FLOAT);
    const Outcome r = run(MIPWARP_RECTIFY, path("in.exr") + " " + path("out.exr") + identityCorners({32, 24}), dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(maxDifference(readRaw(path("out.exr"), CV_32FC4), image), 0.0);
}

// Opaque red on the left, and on the right alpha 0 over bright green: colour no one sees.
TEST_F(Alpha, AHalfTransparentEdgeKeepsTheColourOfItsVisibleSide) {
    for (const int depth : {CV_8U, CV_16U}) {
        const double top = topOf(depth);
        cv::Mat image(32, 40, CV_MAKETYPE(depth, 4), cv::Scalar(0, top, 0, 0));
        image.colRange(0, 20).setTo(cv::Scalar(top, 0, 0, top));
        writeRaw(path("edge.png"), image, cv::mipwarp::io::formatOf(depth));
        for (const Filter& f : filters()) {
            // Rotated and shrunk 1.5 times: the output pixels along the edge mix visible and invisible texels.
            const Outcome r = run(MIPWARP_RECTIFY, path("edge.png") + " " + path("out.png") +
                                                       " --overwrite --corners 3,1,39,5,35,31,1,27 --size 26x20"
                                                       " --filter " + f.name, dir_);
            ASSERT_EQ(r.code, 0) << r.err;
            const cv::Mat got = readRaw(path("out.png"), image.type());
            ASSERT_FALSE(got.empty());
            int edge = 0, mixed = 0;
            for (int y = 0; y < got.rows; ++y)
                for (int x = 0; x < got.cols; ++x) {
                    const cv::Scalar p = depth == CV_8U ? cv::Scalar(got.at<cv::Vec4b>(y, x))
                                                        : cv::Scalar(got.at<cv::Vec4w>(y, x));
                    edge += p[3] > 0 && p[3] < top;
                    // Red where alpha is above 0, not a red-green mix; where alpha
                    // is 0, black or red (a filtered alpha above 0 that rounds to 0).
                    mixed += p[1] != 0 || p[2] != 0 || (p[3] > 0 && p[0] != top);
                }
            EXPECT_GE(edge, 5) << f.name;
            EXPECT_EQ(mixed, 0) << f.name << " depth " << depth;
        }
    }
}

TEST_F(Alpha, AnExrOutputKeepsColourPremultiplied) {
    const cv::Mat image = rgba({32, 24}, CV_8U);
    writeRaw(path("in.png"), image, OIIO::TypeDesc::UINT8);
    const Outcome r = run(MIPWARP_RECTIFY, path("in.png") + " " + path("out.exr") + identityCorners({32, 24}), dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    const cv::Mat got = readRaw(path("out.exr"), CV_32FC4);
    ASSERT_FALSE(got.empty());
    double worst = 0;
    for (int y = 0; y < got.rows; ++y)
        for (int x = 0; x < got.cols; ++x) {
            const cv::Vec4b p = image.at<cv::Vec4b>(y, x);
            const cv::Vec4f q = got.at<cv::Vec4f>(y, x);
            for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(q[k] - std::rint(p[k] * p[3] / 255.0) / 255.0));
            worst = std::max(worst, std::abs(q[3] - p[3] / 255.0));
        }
    EXPECT_LE(worst, 1e-3); // the file's halves
}

// JPEG holds no alpha: the tool writes colour over black and says so (it
// failed before, the read-back finding 3 channels where 4 were written).
TEST_F(Alpha, AJpegOutputHoldsColourOverBlackAndSaysSo) {
    writeRaw(path("in.png"), cv::Mat(24, 32, CV_8UC4, cv::Scalar(200, 100, 50, 128)), OIIO::TypeDesc::UINT8);
    // Over black in codes, c 128 / 255 rounded; in linear light (the default
    // for a PNG), the light of c times 128 / 255, encoded.
    for (const auto& [flag, colour] : {std::pair<std::string, cv::Scalar>{" --no-linear-light", {100, 50, 25}},
                                       std::pair<std::string, cv::Scalar>{"", {147, 72, 34}}}) {
        const Outcome r = run(MIPWARP_RECTIFY, path("in.png") + " " + path("out.jpg") + " --border replicate" +
                                                   " --corners 1,0,30,1,29,20,1,21 --overwrite" + flag, dir_);
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_NE(r.out.find("out.jpg: 31x21, uint8, without alpha (the file format cannot hold it: colour over "
                             "black)\n"), std::string::npos) << r.out;
        const cv::Mat got = readRaw(path("out.jpg"), CV_8UC3);
        ASSERT_FALSE(got.empty());
        // JPEG's own YCbCr round trip moves the linear-light colour by a code.
        EXPECT_LE(maxDifference(got, cv::Mat(got.size(), CV_8UC3, colour)), flag.empty() ? 1.0 : 0.0) << flag;
    }
}

// The labels' shadow was drawn (0, 0, 0, max): on grey and alpha, (0, 0), a transparent hole.
TEST_F(Alpha, ThePlaneLabelsAreOpaqueOnAGreyAndAlphaTexture) {
    cv::Mat texture(32, 32, CV_8UC2);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) texture.at<cv::Vec2b>(y, x) = cv::Vec2b((x / 4 + y / 4) % 2 * 255, 255);
    writeRaw(path("ga.png"), texture, OIIO::TypeDesc::UINT8);
    const Outcome r = run(MIPWARP_PLANE, path("ga.png") + " " + path("all.png") + " --size 160x100 --filter all", dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    const cv::Mat got = readRaw(path("all.png"), CV_8UC2);
    ASSERT_EQ(got.size(), cv::Size(640, 100));
    cv::Mat alpha;
    cv::extractChannel(got, alpha, 1);
    EXPECT_EQ(cv::countNonZero(alpha != 255), 0);
}

} // namespace
} // namespace mipwarp_tools
