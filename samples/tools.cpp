// Shared pieces of the sample tools: command-line values, the two homographies
// and the warp call.
#include "tools.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace mipwarp_tools {
namespace {

[[noreturn]] void fail(const std::string& message) { CV_Error(cv::Error::StsBadArg, message); }

std::string oneLine(std::string s) {
    std::string out;
    for (char c : s) {
        if (c == '\n') c = ' ';
        if (c == ' ' && !out.empty() && out.back() == ' ') continue;
        out += c;
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
}

double radians(double degrees) { return degrees * CV_PI / 180.0; }

} // namespace

const std::vector<Filter>& filters() {
    static const std::vector<Filter> all = {{"gaussian", cv::mipwarp::FILTER_GAUSSIAN},
                                            {"trilinear", cv::mipwarp::FILTER_TRILINEAR},
                                            {"ewa", cv::mipwarp::FILTER_EWA},
                                            {"linear", -1}};
    return all;
}

Filter parseFilter(const std::string& name) {
    for (const Filter& f : filters())
        if (f.name == name) return f;
    fail("unknown filter '" + name + "': use gaussian, trilinear, ewa or linear");
}

int parseBorder(const std::string& name) {
    static const std::vector<std::pair<std::string, int>> borders = {
        {"constant", cv::BORDER_CONSTANT}, {"replicate", cv::BORDER_REPLICATE},
        {"reflect", cv::BORDER_REFLECT},   {"reflect101", cv::BORDER_REFLECT_101},
        {"wrap", cv::BORDER_WRAP},         {"transparent", cv::BORDER_TRANSPARENT}};
    for (const auto& b : borders)
        if (b.first == name) return b.second;
    fail("unknown border '" + name + "': use constant, replicate, reflect, reflect101, wrap or transparent");
}

OIIO::TypeDesc parseFormat(const std::string& name) {
    if (name == "same") return OIIO::TypeUnknown;
    if (name == "uint8") return OIIO::TypeDesc::UINT8;
    if (name == "uint16") return OIIO::TypeDesc::UINT16;
    if (name == "half") return OIIO::TypeDesc::HALF;
    if (name == "float") return OIIO::TypeDesc::FLOAT;
    fail("unknown bit depth '" + name + "': use same, uint8, uint16, half or float");
}

std::vector<double> parseNumbers(const std::string& text, const std::string& what) {
    std::vector<double> values;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        char* end = nullptr;
        const double v = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || !std::isfinite(v))
            fail("bad " + what + " '" + text + "': '" + item + "' is not a number");
        values.push_back(v);
    }
    if (values.empty()) fail("bad " + what + " '" + text + "': no numbers");
    return values;
}

cv::Size parseSize(const std::string& text) {
    const size_t x = text.find('x');
    int w = -1, h = -1;
    char* end = nullptr;
    if (x != std::string::npos) {
        w = (int)std::strtol(text.c_str(), &end, 10);
        const bool wOk = end == text.c_str() + x;
        h = (int)std::strtol(text.c_str() + x + 1, &end, 10);
        if (!wOk || *end != '\0' || x + 1 == text.size()) w = -1;
    }
    if (w < 0 || h < 0 || (w == 0 && h == 0))
        fail("bad size '" + text + "': use WxH, e.g. 640x480 (one side may be 0 to keep the aspect ratio)");
    if (w > 65536 || h > 65536) fail("bad size '" + text + "': each side may be at most 65536");
    return cv::Size(w, h);
}

size_t parseMaxPixels(const std::string& text) {
    char* end = nullptr;
    const unsigned long long n = std::strtoull(text.c_str(), &end, 10);
    if (text.empty() || !std::isdigit((unsigned char)text[0]) || *end != '\0' || n > SIZE_MAX)
        fail("--max-pixels: '" + text + "' is not a count of pixels: give a whole number, 0 for no limit");
    return (size_t)n;
}

cv::Scalar parseScalar(const std::string& text) {
    const std::vector<double> v = parseNumbers(text, "border value");
    if (v.size() > 4) fail("bad border value '" + text + "': at most 4 numbers");
    if (v.size() == 1) return cv::Scalar::all(v[0]);
    cv::Scalar s;
    for (size_t i = 0; i < v.size(); ++i) s[(int)i] = v[i];
    return s;
}

Corners parseCorners(const std::string& text) {
    const std::vector<double> v = parseNumbers(text, "corner list");
    if (v.size() != 8)
        fail("bad corner list '" + text + "': need 8 numbers x0,y0,x1,y1,x2,y2,x3,y3, got " +
             std::to_string(v.size()));
    Corners c;
    for (int i = 0; i < 4; ++i) c[i] = cv::Point2d(v[2 * i], v[2 * i + 1]);
    // Clockwise on screen (y down) makes every turn's cross product positive.
    for (int i = 0; i < 4; ++i) {
        const cv::Point2d a = c[(i + 1) % 4] - c[i], b = c[(i + 2) % 4] - c[(i + 1) % 4];
        if (!(a.cross(b) > 0))
            fail("bad corner list '" + text +
                 "': the corners must form a convex quad, clockwise from top-left (top-left, top-right, "
                 "bottom-right, bottom-left)");
    }
    return c;
}

namespace {

// det[a b c] of three image points as homogeneous (x, y, 1): (a x b) . c.
double det(cv::Point2d a, cv::Point2d b, cv::Point2d c) {
    return (a.y - b.y) * c.x + (b.x - a.x) * c.y + (a.x * b.y - a.y * b.x);
}

} // namespace

double pageAspect(const Corners& c, cv::Size photo) {
    const cv::Point2d m1 = c[0], m2 = c[1], m4 = c[2], m3 = c[3]; // Zhang and He's: TL, TR, BL, BR
    const double k2 = det(m1, m4, m3) / det(m2, m4, m3);
    const double k3 = det(m1, m4, m2) / det(m3, m4, m2);
    const double u0 = (photo.width - 1) * 0.5, v0 = (photo.height - 1) * 0.5; // pixel centres at integers
    // n2, n3: the rectangle's edge directions, homogeneous; then K^-1 n but for the 1/f of x and y.
    const cv::Vec3d n2(k2 * m2.x - m1.x, k2 * m2.y - m1.y, k2 - 1.0), n3(k3 * m3.x - m1.x, k3 * m3.y - m1.y, k3 - 1.0);
    const cv::Vec2d a2(n2[0] - u0 * n2[2], n2[1] - v0 * n2[2]), a3(n3[0] - u0 * n3[2], n3[1] - v0 * n3[2]);
    const double diagonal = std::sqrt((double)photo.width * photo.width + (double)photo.height * photo.height);
    const double low = kFocalRange[0] * diagonal, high = kFocalRange[1] * diagonal;
    // A vanishing point |a| / |n_z| pixels from the principal point, farther than `high`, is at infinity: f unfixed.
    const bool unfixed = std::abs(n2[2]) * high <= cv::norm(a2) || std::abs(n3[2]) * high <= cv::norm(a3);
    double f2 = unfixed ? diagonal * diagonal : -(a2[0] * a3[0] + a2[1] * a3[1]) / (n2[2] * n3[2]); // right angles
    if (f2 < 0) // no camera
        return (cv::norm(c[1] - c[0]) + cv::norm(c[2] - c[3])) / (cv::norm(c[3] - c[0]) + cv::norm(c[2] - c[1]));
    if (!(low * low <= f2 && f2 <= high * high)) f2 = diagonal * diagonal;
    const double w2 = (a2[0] * a2[0] + a2[1] * a2[1]) / f2 + n2[2] * n2[2];
    const double h2 = (a3[0] * a3[0] + a3[1] * a3[1]) / f2 + n3[2] * n3[2];
    return std::sqrt(w2 / h2);
}

cv::Size rectifiedSize(const Corners& c, cv::Size photo, cv::Size requested) {
    if (requested.width > 0 && requested.height > 0) return requested;
    const double ratio = pageAspect(c, photo);
    const auto rounded = [](double x) { return std::max(1, (int)std::lround(x)); };
    if (requested.width > 0) return cv::Size(requested.width, rounded(requested.width / ratio));
    if (requested.height > 0) return cv::Size(rounded(requested.height * ratio), requested.height);
    const double h = std::max(cv::norm(c[3] - c[0]), cv::norm(c[2] - c[1]));
    const double w = std::max(std::max(cv::norm(c[1] - c[0]), cv::norm(c[2] - c[3])), h * ratio);
    return cv::Size(rounded(w), rounded(w / ratio));
}

cv::Matx33d rectifyHomography(const Corners& c, cv::Size size) {
    const double w = size.width - 0.5, h = size.height - 0.5;
    const cv::Point2f from[4] = {c[0], c[1], c[2], c[3]};
    const cv::Point2f to[4] = {{-0.5f, -0.5f}, {(float)w, -0.5f}, {(float)w, (float)h}, {-0.5f, (float)h}};
    return cv::Matx33d(cv::getPerspectiveTransform(from, to, cv::DECOMP_LU));
}

cv::Matx33d groundPlaneHomography(cv::Size texture, cv::Size output, const GroundCamera& cam) {
    if (!(cam.height > 0) || !std::isfinite(cam.height)) fail("the camera height must be positive");
    if (!(cam.pitch > 0 && cam.pitch <= 90)) fail("the pitch must be in (0, 90] degrees: the camera looks down");
    if (!(cam.fov > 0 && cam.fov < 180)) fail("the field of view must be in (0, 180) degrees");
    if (!(std::abs(cam.yaw) <= 360)) fail("the yaw must be in [-360, 360] degrees");
    const double p = radians(cam.pitch), y = radians(cam.yaw);
    const double f = output.width * 0.5 / std::tan(radians(cam.fov) * 0.5);
    const cv::Matx33d K(f, 0, (output.width - 1) * 0.5, 0, f, (output.height - 1) * 0.5, 0, 0, 1);
    // Rows: the camera's right, down and forward axes in ground coordinates
    // (x east, y north, z up); forward is pitched down, then yawed to the right.
    const cv::Matx33d R(std::cos(y), -std::sin(y), 0,                                    //
                        -std::sin(p) * std::sin(y), -std::sin(p) * std::cos(y), -std::cos(p), //
                        std::cos(p) * std::sin(y), std::cos(p) * std::cos(y), -std::sin(p));
    // Texture pixel (u, v, 1) to the ground point minus the camera centre. The
    // texture's centre goes where the optical axis meets the ground, in front
    // of the camera: the warp takes the source's centre to be in front when the
    // horizon crosses the image.
    const double s = 1.0 / texture.width, ahead = cam.height / std::tan(p);
    const double centreU = (texture.width - 1) * 0.5, centreV = (texture.height - 1) * 0.5;
    const cv::Matx33d G(s, 0, -centreU * s + ahead * std::sin(y), //
                        0, -s, centreV * s + ahead * std::cos(y), //
                        0, 0, -cam.height);
    return K * R * G;
}

double topOf(int depth) { return depth == CV_8U ? 255.0 : depth == CV_16U ? 65535.0 : 1.0; }

namespace {

// `op` on each pixel's channels in double, a row at a time (no image-sized
// copy in double), into a new Mat of `depth`: convertTo rounds half to even
// and saturates. The Python twin (_common._in_float64) does the same.
template <class Op>
cv::Mat inDouble(const cv::Mat& src, int depth, Op op) {
    cv::Mat dst(src.size(), CV_MAKETYPE(depth, src.channels())), row;
    const int cn = src.channels();
    for (int y = 0; y < src.rows; ++y) {
        src.row(y).convertTo(row, CV_64F);
        double* p = row.ptr<double>();
        for (int x = 0; x < src.cols; ++x, p += cn) op(p);
        cv::Mat out = dst.row(y);
        row.convertTo(out, depth);
    }
    return dst;
}

// Colour times alpha over the depth's largest value, rounded once to float
// (double for a double file): what the filters average where there is alpha.
cv::Mat premultiplied(const cv::Mat& level, int alpha, bool multiply) {
    const double top = topOf(level.depth());
    const int cn = level.channels();
    return inDouble(level, level.depth() == CV_64F ? CV_64F : CV_32F, [&](double* p) {
        for (int k = 0; multiply && k < cn; ++k)
            if (k != alpha) p[k] = p[k] * p[alpha] / top;
    });
}

} // namespace

namespace {

//! Whether a colour space's name is sRGB's encoding ("sRGB", OpenImageIO 3's
//! "srgb_rec709_scene"), not a linear one ("lin_srgb", "Linear") or another.
bool namesSRGB(std::string name) {
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return (char)std::tolower(c); });
    return name.find("srgb") != std::string::npos && name.find("lin") == std::string::npos;
}

//! Whether a file's levels are decoded to linear light, and the report's words for why (or why not).
std::pair<bool, std::string> linearLightFor(LinearLight light, const std::string& path, int depth,
                                            const cv::mipwarp::io::ImageAlpha& alpha, int cn) {
    if (light == LinearLight::OFF) return {false, "sRGB codes averaged as they are (--no-linear-light)"};
    const bool codes = depth == CV_8U || depth == CV_16U;
    const bool alphaLast = alpha.channel < 0 || (alpha.channel == cn - 1 && (cn == 2 || cn == 4) && alpha.unassociated);
    const char* refusal = !codes      ? "its pixels are floats, linear light already"
                          : !alphaLast ? "its alpha is not the last of 2 or 4 channels stored unassociated"
                                       : nullptr;
    if (light == LinearLight::ON) {
        if (refusal) CV_Error(cv::Error::StsBadArg, "--linear-light decodes sRGB codes, but '" + path + "': " + refusal);
        return {true, "linear light (--linear-light)"};
    }
    if (refusal) return {false, std::string("as stored: ") + refusal};
    const std::string space = cv::mipwarp::io::colorSpace(path);
    if (space.empty()) return {true, "linear light (no colour space in the file: sRGB assumed)"};
    if (namesSRGB(space)) return {true, "linear light (the file says " + space + ")"};
    return {false, "as stored (the file says " + space + ", not sRGB)"};
}

} // namespace

Source readSource(const std::string& path, size_t maxPixels, LinearLight light) {
    OIIO::TypeDesc format;
    cv::mipwarp::io::ImageAlpha alpha;
    std::vector<cv::Mat> levels = cv::mipwarp::io::readLevels(path, &format, &alpha, maxPixels);
    const int depth = levels[0].depth(), count = (int)levels.size();
    const auto [linear, why] = linearLightFor(light, path, depth, alpha, levels[0].channels());
    // In linear light the core premultiplies, and the file's own MIP levels are decoded alike.
    for (cv::Mat& level : levels)
        if (linear) cv::mipwarp::toLinearLight(level, level);
        else if (alpha.channel >= 0) level = premultiplied(level, alpha.channel, alpha.unassociated);
    return Source{cv::mipwarp::io::pyramidOf(levels, path), format, depth, alpha.channel, count, linear, why};
}

double pyramidTop(const Source& source) {
    if (!source.linear) return topOf(source.depth);
    return CV_MAT_DEPTH(source.pyramid.type()) == CV_16U ? 65535.0 : 1.0;
}

cv::Mat warp(const Source& source, const cv::Matx33d& M, cv::Size size, const WarpOptions& o) {
    cv::Scalar value = o.borderValue;
    if (source.linear)
        value = cv::mipwarp::linearLightValue(value, CV_MAKETYPE(source.depth, source.pyramid.level(0).channels()));
    else if (source.alpha >= 0 && source.alpha < 4)
        for (int k = 0; k < 4; ++k)
            if (k != source.alpha) value[k] = value[k] * value[source.alpha] / topOf(source.depth);
    // BORDER_TRANSPARENT keeps what dst held: start from zeros, not uninitialised memory.
    cv::Mat dst = cv::Mat::zeros(size, source.pyramid.type());
    if (o.filter.mipwarp < 0) {
        cv::warpPerspective(source.pyramid.level(0), dst, M, size, cv::INTER_LINEAR, o.border, value);
    } else {
        cv::mipwarp::WarpParams params;
        params.filter = o.filter.mipwarp;
        params.texels = o.texels;
        cv::mipwarp::warpPerspective(source.pyramid, dst, M, size, cv::INTER_LINEAR, o.border, value, params);
    }
    return dst;
}

namespace {

//! A warp of a linear pyramid encoded to the file's codes, unassociated (the
//! alpha channel `overBlack` taken as 1: the premultiplied colour, over black).
cv::Mat encoded(const cv::Mat& warped, const Source& source, int overBlack = -1) {
    cv::Mat linear = warped, out;
    if (overBlack >= 0) {
        std::vector<cv::Mat> channels;
        cv::split(warped, channels);
        channels[overBlack].setTo(1.0);
        cv::merge(channels, linear);
    }
    cv::mipwarp::fromLinearLight(linear, out, CV_MAKETYPE(source.depth, warped.channels()));
    return out;
}

} // namespace

cv::Mat stored(const cv::Mat& warped, const Source& source, const std::string& output) {
    if (source.alpha < 0) return source.linear ? encoded(warped, source) : warped;
    using cv::mipwarp::io::AlphaStorage;
    const AlphaStorage storage = cv::mipwarp::io::alphaStorage(output);
    const double top = topOf(source.depth);
    const int cn = warped.channels(), a = source.alpha;
    // Premultiplied in linear light: encoded unassociated, then premultiplied
    // in codes for a format that stores it so (as from a pyramid of codes).
    const bool divide = !source.linear && storage == AlphaStorage::UNASSOCIATED;
    const bool multiply = source.linear && storage == AlphaStorage::ASSOCIATED;
    const cv::Mat from = source.linear ? encoded(warped, source, storage == AlphaStorage::NONE ? a : -1) : warped;
    cv::Mat out = inDouble(from, source.depth, [&](double* p) {
        for (int k = 0; (divide || multiply) && k < cn; ++k)
            if (k != a) p[k] = divide ? (p[a] > 0 ? p[k] * top / p[a] : 0.0) : p[k] * p[a] / top;
    });
    if (storage != AlphaStorage::NONE) return out;
    std::vector<cv::Mat> channels;
    cv::split(out, channels);
    channels.erase(channels.begin() + a);
    cv::merge(channels, out);
    return out;
}

std::string alphaDropped(const Source& source, const std::string& output) {
    return source.alpha >= 0 && cv::mipwarp::io::alphaStorage(output) == cv::mipwarp::io::AlphaStorage::NONE
               ? ", without alpha (the file format cannot hold it: colour over black)"
               : "";
}

void startCommandLine(OIIO::ArgParse& ap, const std::string& tool, const std::string& intro, const std::string& usage,
                      const std::string& example, std::vector<std::string>& files) {
    // Errors are thrown, so that every tool reports them on one line; --help
    // and --version print, and stop the parse.
    ap.exit_on_error(false).add_help(true).print_defaults(true).add_version(tool + " " + MIPWARP_VERSION);
    ap.intro(tool + " -- " + intro).usage(tool + " " + usage).epilog("Example:\n  " + tool + " " + example + "\n");
    ap.arg("filename").hidden().action([&files](OIIO::cspan<const char*> a) { files.emplace_back(a[0]); });
}

bool parseCommandLine(OIIO::ArgParse& ap, int argc, const char** argv, const std::vector<std::string>& files,
                      const char* source) {
    ap.arg("--texels M")
        .help("texel budget per pixel of the gaussian filter, in [1, 1024]")
        .defaultval(cv::mipwarp::WarpParams().texels);
    ap.arg("--depth FORMAT")
        .help(std::string("output bit depth: same (as ") + source + "), uint8, uint16, half or float")
        .defaultval("same");
    ap.arg("--max-pixels N")
        .help(std::string("refuse ") + source + " where its header claims more pixels (a decompression bomb); 0 for no "
              "limit (16384x16384)")
        .defaultval(std::to_string(cv::mipwarp::io::kMaxPixels));
    ap.arg("--overwrite").help("replace OUTPUT if it exists (never the input)");
    ap.arg("--linear-light")
        .help(std::string("filter in linear light: decode ") + source + "'s sRGB codes, average light, encode the "
              "result (the default for 8- and 16-bit files whose metadata says sRGB or names no colour space; float "
              "files such as OpenEXR are linear already)");
    ap.arg("--no-linear-light").help("average the codes as they are stored, as OpenCV's warp does");
    // "--name=value" as "--name value": ArgParse takes only the latter, argparse both.
    std::vector<std::string> split;
    for (int i = 0; i < argc; ++i) {
        const std::string a = argv[i];
        const size_t eq = a.find('=');
        if (i > 0 && a.rfind("--", 0) == 0 && eq != std::string::npos) {
            split.push_back(a.substr(0, eq));
            split.push_back(a.substr(eq + 1));
        } else {
            split.push_back(a);
        }
    }
    std::vector<const char*> args;
    for (const std::string& a : split) args.push_back(a.c_str());
    if (ap.parse_args((int)args.size(), args.data()) < 0) fail(ap.geterror() + " (see --help)");
    if (ap.aborted()) return false;
    if (files.size() != 2) fail(std::string("need ") + source + " and OUTPUT (see --help)");
    const int texels = ap["texels"].get<int>();
    if (texels < 1 || texels > 1024) fail(cv::format("--texels %d: the texel budget must be in [1, 1024]", texels));
    linearLightOf(ap);
    return true;
}

LinearLight linearLightOf(OIIO::ArgParse& ap) {
    const bool on = ap["linear-light"].get<int>() != 0, off = ap["no-linear-light"].get<int>() != 0;
    if (on && off) fail("--linear-light and --no-linear-light contradict each other: give one");
    return on ? LinearLight::ON : off ? LinearLight::OFF : LinearLight::FROM_FILE;
}

void prepareOutput(const std::string& output, const std::string& input, bool overwrite) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::equivalent(output, input, ec))
        fail("the output '" + output + "' is the input: the tools never overwrite their input");
    if (fs::exists(fs::symlink_status(output, ec)) && !overwrite)
        fail("the output '" + output + "' exists: give --overwrite to replace it");
    cv::mipwarp::io::checkWritable(output);
    cv::mipwarp::io::removeStaleTemporaries(output);
}

std::string mipLevelsInFile(int n) {
    return std::to_string(n) + (n == 1 ? " MIP level" : " MIP levels") + " in the file";
}

std::string formatWritten(OIIO::TypeDesc asked, OIIO::TypeDesc held) {
    return held == asked ? held.c_str() : std::string(held.c_str()) + " (the file format cannot hold " + asked.c_str() + ")";
}

int runTool(const char* tool, const std::function<int()>& body) {
    // A reader that left (`| head`) is no failure: the report's lines then go
    // nowhere, rather than SIGPIPE ending the tool after its work is done.
    std::signal(SIGPIPE, SIG_IGN);
    try {
        return body();
    } catch (const cv::Exception& e) {
        std::cerr << tool << ": error: " << oneLine(e.err) << "\n";
    } catch (const std::exception& e) {
        std::cerr << tool << ": error: " << oneLine(e.what()) << "\n";
    }
    return 1;
}

std::string formatMatrix(const cv::Matx33d& M) {
    std::string s;
    for (int r = 0; r < 3; ++r)
        s += cv::format("  [%14.8g %14.8g %14.8g]\n", M(r, 0), M(r, 1), M(r, 2));
    return s;
}

} // namespace mipwarp_tools
