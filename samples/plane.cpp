// mipwarp_plane: a texture tiled on an infinite ground plane, seen from a
// camera above it: the horizon test of the paper's Figure 5, where every
// level of detail appears in one picture and aliasing shows near the horizon.
#include "tools.hpp"

#include <chrono>
#include <iostream>

namespace {

using namespace mipwarp_tools;

// The filter's name in the panel's top-left corner, light on a dark shadow so
// it reads on any texture; alpha (channel `alpha`, if any) is opaque under the
// text. `white` is the source's largest value. Each is drawn as a coverage
// mask on 8 bits (cv2 5 draws text on 8-bit images only; the Python twin does
// the same) and composited over the panel: panel (1 - k) + colour k, which on
// a premultiplied panel is the text over the image.
void label(cv::Mat& panel, const std::string& text, double white, int alpha) {
    const double scale = std::max(0.5, panel.rows / 400.0);
    const int thickness = std::max(1, (int)std::lround(scale * 2));
    const cv::Point at(int(10 * scale), int(30 * scale));
    cv::Scalar shadow;
    if (alpha >= 0 && alpha < 4) shadow[alpha] = white;
    const int cn = panel.channels();
    const std::pair<cv::Scalar, int> strokes[] = {{shadow, thickness + 3}, {cv::Scalar::all(white), thickness}};
    for (const auto& [colour, width] : strokes) {
        cv::Mat cover = cv::Mat::zeros(panel.size(), CV_8U), k, p;
        cv::putText(cover, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255), width, cv::LINE_AA);
        cover.convertTo(k, CV_64F, 1 / 255.0);
        cv::merge(std::vector<cv::Mat>(cn, k), k);
        panel.convertTo(p, CV_64F);
        p = p.mul(cv::Scalar::all(1) - k) + cv::Mat(panel.size(), CV_64FC(cn), colour).mul(k);
        p.convertTo(panel, panel.depth());
    }
}

// ArgParse keeps its numbers as float; the camera is read at full precision.
double number(OIIO::ArgParse& ap, const char* name) {
    const std::vector<double> v = parseNumbers(ap[name].as_string(), std::string("--") + name);
    if (v.size() != 1) CV_Error(cv::Error::StsBadArg, std::string("--") + name + " takes one number");
    return v[0];
}

int plane(int argc, const char** argv) {
    std::vector<std::string> files;
    GroundCamera camera;
    OIIO::ArgParse ap;
    startCommandLine(ap, "mipwarp_plane", "a texture tiled on an infinite ground plane, filtered by mipwarp",
                     "TEXTURE OUTPUT [options]",
                     "texture.png plane.png --size 480x300 --height 0.2 --pitch 12 --yaw 25 --filter all", files);
    ap.arg("--size WxH").help("output size of each view").defaultval("640x400");
    ap.arg("--height H").help("camera height above the plane, in texture widths").defaultval(camera.height);
    ap.arg("--pitch DEG").help("degrees the camera looks below the horizon, in (0, 90]").defaultval(camera.pitch);
    ap.arg("--yaw DEG").help("degrees the camera turns right").defaultval(camera.yaw);
    ap.arg("--fov DEG").help("horizontal field of view in degrees").defaultval(camera.fov);
    ap.arg("--filter NAME").help("gaussian, trilinear, ewa, linear (OpenCV's warp, unfiltered), or all for a "
                                 "labelled montage of every filter side by side").defaultval("gaussian");
    if (!parseCommandLine(ap, argc, argv, files, "TEXTURE")) return 0;
    const cv::Size size = parseSize(ap["size"].as_string());
    if (size.width == 0 || size.height == 0) CV_Error(cv::Error::StsBadArg, "--size needs both sides, e.g. 640x400");
    camera.height = number(ap, "height");
    camera.pitch = number(ap, "pitch");
    camera.yaw = number(ap, "yaw");
    camera.fov = number(ap, "fov");
    const std::string filterName = ap["filter"].as_string();
    const std::vector<Filter> chosen = filterName == "all" ? filters() : std::vector<Filter>{parseFilter(filterName)};
    WarpOptions options;
    options.texels = ap["texels"].get<int>();
    options.border = cv::BORDER_WRAP; // the texture tiles the whole plane
    const OIIO::TypeDesc depth = parseFormat(ap["depth"].as_string());
    const size_t maxPixels = parseMaxPixels(ap["max-pixels"].as_string());
    const std::string &input = files[0], &output = files[1];
    prepareOutput(output, input, ap["overwrite"].get<int>() != 0);

    const Source source = readSource(input, maxPixels, linearLightOf(ap));
    const cv::Matx33d M = groundPlaneHomography(source.pyramid.size(), size, camera);
    cv::Mat result(size.height, size.width * (int)chosen.size(), source.pyramid.type());
    std::string times;
    for (size_t i = 0; i < chosen.size(); ++i) {
        options.filter = chosen[i];
        const auto start = std::chrono::steady_clock::now();
        cv::Mat panel = result.colRange((int)i * size.width, (int)(i + 1) * size.width);
        warp(source, M, size, options).copyTo(panel);
        times += cv::format(" %s %.1f ms", chosen[i].name.c_str(),
                            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        if (chosen.size() > 1) label(panel, chosen[i].name, pyramidTop(source), source.alpha);
    }
    const OIIO::TypeDesc outFormat = depth == OIIO::TypeUnknown ? source.format : depth;
    const std::string held =
        formatWritten(outFormat, cv::mipwarp::io::writeImage(output, stored(result, source, output), outFormat)) +
        alphaDropped(source, output);

    const cv::Mat& src = source.pyramid.level(0);
    std::cout << "texture " << input << ": " << src.cols << "x" << src.rows << ", " << src.channels() << " channels, "
              << source.format.c_str() << ", " << mipLevelsInFile(source.levels) << "\n"
              << "output  " << output << ": " << result.cols << "x" << result.rows << ", " << held << "\n"
              << cv::format("camera  height %g, pitch %g, yaw %g, fov %g\n", camera.height, camera.pitch, camera.yaw,
                            camera.fov)
              << "light   " << source.light << "\n"
              << "homography (texture to output pixels):\n" << formatMatrix(M) << "time   " << times << "\n";
    return 0;
}

} // namespace

int main(int argc, const char** argv) {
    return runTool("mipwarp_plane", [&] { return plane(argc, argv); });
}
