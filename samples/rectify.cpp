// mipwarp_rectify: a photo of a planar object (a page, a sign, a facade) and
// its four corners in, a fronto-parallel image of it out.
#include "tools.hpp"

#include <opencv2/core/persistence.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>

namespace {

using namespace mipwarp_tools;

// The corners from a JSON file: {"corners": [[x0, y0], [x1, y1], [x2, y2], [x3, y3]]}.
std::string cornersFromJson(const std::string& path) {
    cv::FileStorage fs;
    try {
        fs.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_JSON);
    } catch (const cv::Exception&) {
    }
    if (!fs.isOpened()) CV_Error(cv::Error::StsBadArg, "cannot read the corner file '" + path + "' as JSON");
    const cv::FileNode node = fs["corners"];
    std::string list;
    if (node.isSeq())
        for (const cv::FileNode& point : node)
            for (const cv::FileNode& v : point) list += (list.empty() ? "" : ",") + cv::format("%.17g", (double)v);
    if (list.empty())
        CV_Error(cv::Error::StsBadArg, "the corner file '" + path +
                                           "' needs {\"corners\": [[x0, y0], [x1, y1], [x2, y2], [x3, y3]]}");
    return list;
}

int rectify(int argc, const char** argv) {
    std::vector<std::string> files;
    OIIO::ArgParse ap;
    startCommandLine(ap, "mipwarp_rectify", "a fronto-parallel image of a planar object in a photo, filtered by mipwarp",
                     "INPUT OUTPUT --corners x0,y0,x1,y1,x2,y2,x3,y3 [options]",
                     "photo.jpg page.png --corners 300,120,820,190,900,860,180,820 --size 850x1100", files);
    ap.arg("--corners CORNERS")
        .help("the object's corners clockwise from top-left, in pixel coordinates of INPUT: "
              "x0,y0,x1,y1,x2,y2,x3,y3, or a JSON file {\"corners\": [[x0, y0], ...]}");
    ap.arg("--size WxH").help("output size (default: the page's shape, its aspect ratio from the corners as a camera sees "
                              "them, no edge shrunk; one side 0 keeps that aspect ratio)");
    ap.arg("--filter NAME").help("gaussian, trilinear, ewa or linear (OpenCV's warp, unfiltered)").defaultval("gaussian");
    ap.arg("--border MODE").help("constant, replicate, reflect, reflect101, wrap or transparent").defaultval("constant");
    ap.arg("--border-value V").help("value outside INPUT with constant border: one number, or one per channel").defaultval("0");
    if (!parseCommandLine(ap, argc, argv, files, "INPUT")) return 0;
    const std::string cornerText = ap["corners"].as_string();
    if (cornerText.empty()) CV_Error(cv::Error::StsBadArg, "need --corners x0,y0,x1,y1,x2,y2,x3,y3 (see --help)");
    const Corners corners =
        parseCorners(std::filesystem::is_regular_file(cornerText) ? cornersFromJson(cornerText) : cornerText);
    const std::string size = ap["size"].as_string();
    const cv::Size requested = size.empty() ? cv::Size() : parseSize(size);
    WarpOptions options;
    options.filter = parseFilter(ap["filter"].as_string());
    options.texels = ap["texels"].get<int>();
    options.border = parseBorder(ap["border"].as_string());
    options.borderValue = parseScalar(ap["border-value"].as_string());
    const OIIO::TypeDesc depth = parseFormat(ap["depth"].as_string());
    const size_t maxPixels = parseMaxPixels(ap["max-pixels"].as_string());
    const std::string &input = files[0], &output = files[1];
    prepareOutput(output, input, ap["overwrite"].get<int>() != 0);

    const auto start = std::chrono::steady_clock::now();
    const Source source = readSource(input, maxPixels, linearLightOf(ap));
    const auto read = std::chrono::steady_clock::now();
    const cv::Size dsize = rectifiedSize(corners, source.pyramid.size(), requested);
    const cv::Matx33d M = rectifyHomography(corners, dsize);
    const cv::Mat result = stored(warp(source, M, dsize, options), source, output);
    const auto warped = std::chrono::steady_clock::now();
    const OIIO::TypeDesc outFormat = depth == OIIO::TypeUnknown ? source.format : depth;
    const std::string held =
        formatWritten(outFormat, cv::mipwarp::io::writeImage(output, result, outFormat)) + alphaDropped(source, output);
    const auto written = std::chrono::steady_clock::now();

    const auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    const cv::Mat& src = source.pyramid.level(0);
    std::cout << "input   " << input << ": " << src.cols << "x" << src.rows << ", " << src.channels() << " channels, "
              << source.format.c_str() << ", " << mipLevelsInFile(source.levels) << "\n"
              << "output  " << output << ": " << dsize.width << "x" << dsize.height << ", " << held
              << "\nfilter  " << options.filter.name << " (texels " << options.texels << ")\nlight   " << source.light << "\n"
              << "homography (input to output pixels):\n" << formatMatrix(M)
              << cv::format("time    read and pyramid %.1f ms, warp %.1f ms, write %.1f ms\n", ms(start, read), ms(read, warped),
                            ms(warped, written));
    return 0;
}

} // namespace

int main(int argc, const char** argv) {
    return runTool("mipwarp_rectify", [&] { return rectify(argc, argv); });
}
