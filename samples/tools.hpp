// What the sample tools share: the names of filters, borders and formats on
// their command lines, the two homographies they build (rectification and the
// ground-plane camera), and the warp they run. The tests call these too, so a
// tool's output can be checked against the library called directly.
#ifndef MIPWARP_SAMPLES_TOOLS_HPP
#define MIPWARP_SAMPLES_TOOLS_HPP

#include <opencv2/mipwarp.hpp>
#include <opencv2/mipwarp_io.hpp>

#include <OpenImageIO/argparse.h>

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace mipwarp_tools {

//! A filter a tool can run: mipwarp's three, or OpenCV's own warp as the aliased baseline.
struct Filter {
    std::string name; //!< as on the command line: gaussian, trilinear, ewa, linear
    int mipwarp;      //!< a cv::mipwarp::FootprintFilter, or -1 for cv::warpPerspective with INTER_LINEAR
};

//! Every filter, in the order of the montage.
const std::vector<Filter>& filters();
//! The filter called `name`; throws listing the names otherwise.
Filter parseFilter(const std::string& name);
//! constant, replicate, reflect, reflect101, wrap, transparent as a cv::BorderTypes.
int parseBorder(const std::string& name);
//! same (TypeUnknown), uint8, uint16, half or float.
OIIO::TypeDesc parseFormat(const std::string& name);
//! "WxH" with W, H > 0, or with one of them 0 for "from the other and the aspect ratio".
cv::Size parseSize(const std::string& text);
//! A comma-separated list of numbers, `what` naming it in the error message.
std::vector<double> parseNumbers(const std::string& text, const std::string& what);

//! The four corners of a planar object, clockwise from top-left, in pixel coordinates.
using Corners = std::array<cv::Point2d, 4>;
//! "x0,y0,x1,y1,x2,y2,x3,y3"; throws unless it is 8 finite numbers forming a convex quad.
Corners parseCorners(const std::string& text);

//! The focal lengths, in photo diagonals, at which pageAspect believes the corners fix a camera's (an
//! ultra-wide phone lens is 0.3, a long telephoto 20); outside, it assumes a normal lens, one diagonal.
constexpr double kFocalRange[2] = {0.3, 20.0};

/** @brief Width over height of the rectangle the quad images, for a camera of
square pixels with its principal point at the centre of a `photo`-sized image:
Zhang and He, "Whiteboard scanning and image enhancement" (Digital Signal
Processing 17, 2007), its pose and aspect ratio of a rectangle: the edges'
vanishing directions from the corners, the focal length from their right
angle, the ratio from their lengths through the inverse camera matrix
(docs/samples.md). Where the corners hardly fix the focal length (outside
kFocalRange: a pair of edges parallel in the photo leaves it unfixed, a
near-affine quad nearly so), a normal lens is assumed, which for an affine quad
gives the ratio of its edges; where they admit no such camera (f^2 < 0), the
mean of opposite edges. The Python twin is
_common.page_aspect, operation for operation.
*/
double pageAspect(const Corners& corners, cv::Size photo);

/** @brief The output size for the corners in a `photo`-sized image: the page's
aspect ratio (pageAspect), at the scale where neither the longer of the top and
bottom edges nor the longer of the sides is shrunk. A 0 in `requested` is
filled in from the other side and that ratio; a full `requested` is returned as is.
*/
cv::Size rectifiedSize(const Corners& corners, cv::Size photo, cv::Size requested = cv::Size());

/** @brief The homography taking the corners to the outer corners of a
`size` image: (-0.5, -0.5), (w - 0.5, -0.5), (w - 0.5, h - 0.5), (-0.5, h - 0.5),
since pixel centres are at integers and the object's edges are the image's.
*/
cv::Matx33d rectifyHomography(const Corners& corners, cv::Size size);

//! A pinhole camera above an infinite ground plane (the paper's Figure 5 setting).
struct GroundCamera {
    double height = 0.25; //!< above the plane, in texture widths (one tile of the texture is 1 x aspect)
    double pitch = 20.0;  //!< degrees below the horizon of the optical axis, in (0, 90]
    double yaw = 30.0;    //!< degrees, turning right, about the vertical
    double fov = 60.0;    //!< horizontal field of view in degrees, in (0, 180)
};

/** @brief The homography from texture pixels to output pixels for a texture
tiled on the ground plane z = 0, seen by `camera` in an `output` image.

Texture pixels are squares 1 / texture.width wide on the ground, with rows
running away from the camera when yaw is 0 (the texture reads upright), and
the texture's centre lies where the optical axis meets the ground, so it is
at the image centre. The focal length is (output.width / 2) / tan(fov / 2)
with the principal point at the image centre; the horizon is the row
cy - f tan(pitch). Points above it have w < 0 (behind the camera).
*/
cv::Matx33d groundPlaneHomography(cv::Size texture, cv::Size output, const GroundCamera& camera);

//! Whether a tool filters its source in linear light (--linear-light, --no-linear-light).
enum class LinearLight {
    FROM_FILE, //!< neither flag: in linear light where the file holds 8- or 16-bit codes its metadata calls sRGB, or names no colour space
    ON,        //!< --linear-light: the file's codes are sRGB whatever its metadata says
    OFF        //!< --no-linear-light: the codes are averaged as they are, as cv2 does
};

//! The options every warp of a tool takes.
struct WarpOptions {
    Filter filter{"gaussian", cv::mipwarp::FILTER_GAUSSIAN};
    int texels = 32;
    int border = cv::BORDER_CONSTANT;
    cv::Scalar borderValue; //!< in the source file's units, colour unassociated from alpha
};

/** @brief An image a tool warps, as its filters must read it.

Where the file has alpha, colour is filtered premultiplied (associated), so
that colour under alpha 0 does not bleed into the pixels beside it: the
pyramid holds c a / max and a, in CV_32F (CV_64F for a double file), computed
in double and rounded once; a file that stores alpha premultiplied (OpenEXR)
is only converted. Without alpha the pyramid holds the file's pixels.
*/
struct Source {
    cv::mipwarp::Mipmap pyramid; //!< the file's own MIP levels, or built from level 0
    OIIO::TypeDesc format;       //!< the file's pixel format
    int depth = CV_8U;           //!< the depth the file's pixels read as (io::depthOf), the result's
    int alpha = -1;              //!< the alpha channel, or -1
    int levels = 1;              //!< MIP levels in the file
    bool linear = false;         //!< the pyramid holds the file's levels decoded to linear light (cv::mipwarp::toLinearLight), premultiplied where there is alpha
    std::string light = "as stored"; //!< how the pixels are filtered and why, for the report
};

/** @brief Reads `path` into a Source; throws as cv::mipwarp::io::readImage does (beyond `maxPixels` too).

In linear light (`light`, decided from the file for FROM_FILE) every level of
the file is decoded by cv::mipwarp::toLinearLight, which premultiplies colour
by alpha in linear light (alpha must then be the last of 2 or 4 channels, and
stored unassociated). FROM_FILE decodes 8- and 16-bit files whose metadata
says sRGB or names no colour space (the convention of photos, scans and the
web), and leaves float files (linear light already: OpenEXR) and files that
name another colour space; ON throws where the pixels are no codes.
*/
Source readSource(const std::string& path, size_t maxPixels = cv::mipwarp::io::kMaxPixels,
                  LinearLight light = LinearLight::FROM_FILE);
//! The largest value of a Source's pyramid: topOf(depth), or the linear working type's (65535 or 1).
double pyramidTop(const Source& source);
//! --linear-light and --no-linear-light as parsed by parseCommandLine (both at once throw).
LinearLight linearLightOf(OIIO::ArgParse& ap);
//! --max-pixels: a count of pixels, 0 for no limit.
size_t parseMaxPixels(const std::string& text);

/** @brief Warps with `M` (source to destination) into a new `size` image, in
the pyramid's type (premultiplied where the source has alpha: see stored).
cv::warpPerspective reads level 0 for the linear filter, mipwarp the pyramid
otherwise. BORDER_TRANSPARENT leaves zeros; a constant border's colour is
premultiplied by its alpha as the source is.
*/
cv::Mat warp(const Source& source, const cv::Matx33d& M, cv::Size size, const WarpOptions& options);

/** @brief A warp's result as the file `output` stores it, in the source's depth.

Premultiplied colour is divided by alpha for a format that stores it
unassociated (cv::mipwarp::io::alphaStorage: PNG, TIFF, Targa), in double, and
colour is 0 where alpha is 0, as OpenImageIO's unpremult and ImageMagick
leave it; it stays premultiplied for OpenEXR, and for a format without alpha
(JPEG) the alpha channel is dropped: colour over black. Integers are rounded
half to even and saturated. An identity warp of an 8- or 16-bit file thus
gives back every pixel whose alpha is above 0, bit for bit.
*/
cv::Mat stored(const cv::Mat& warped, const Source& source, const std::string& output);

//! ", without alpha (...)" for the report where stored() dropped the source's alpha, else "".
std::string alphaDropped(const Source& source, const std::string& output);

//! The largest value of a depth's pixels as the tools read them: 255, 65535, or 1 for floats.
double topOf(int depth);

//! Scalar from a list of 1 to 4 numbers (a single one fills every channel).
cv::Scalar parseScalar(const std::string& text);

/** @brief The command line every tool starts with: --help, --version and two
positional file names collected into `files`. The tool adds its options next;
the help prints their defaults.
@param tool the program's name, which starts the intro, the usage, the example and the version.
@param intro what the tool does; usage, the arguments after the name; example, an example's.
*/
void startCommandLine(OIIO::ArgParse& ap, const std::string& tool, const std::string& intro, const std::string& usage,
                      const std::string& example, std::vector<std::string>& files);
/** @brief Adds the options every tool ends with (--texels, --depth, --max-pixels, --overwrite), then parses.
An option's value may follow it (`--corners -1,0,...`) or join it with `=`
(`--corners=-1,0,...`), as in the Python twins.
@param source the input's name in the usage (INPUT, TEXTURE), for the help and messages.
@return false when --help or --version was asked for (and printed).
@throws cv::Exception on an unknown option, or unless exactly two files were given.
*/
bool parseCommandLine(OIIO::ArgParse& ap, int argc, const char** argv, const std::vector<std::string>& files,
                      const char* source);

/** @brief Throws unless `output` may be written: it is not `input` (never, not
even with `overwrite`), it does not exist unless `overwrite`, and
cv::mipwarp::io::checkWritable passes. Then removes the temporaries a killed
run left for it. Call it before any work.
*/
void prepareOutput(const std::string& output, const std::string& input, bool overwrite);

//! The report's words for the `levels` MIP levels a file holds, as the Python twins print them.
std::string mipLevelsInFile(int levels);
//! The output's format for the report, saying so where the file format could not hold the one asked for.
std::string formatWritten(OIIO::TypeDesc asked, OIIO::TypeDesc held);

//! Runs a tool's body: a cv::Exception or std::exception becomes
//! "tool: error: message" on one line of stderr and exit code 1.
int runTool(const char* tool, const std::function<int()>& body);

//! The matrix, row by row, for the tools' report.
std::string formatMatrix(const cv::Matx33d& M);

} // namespace mipwarp_tools

#endif // MIPWARP_SAMPLES_TOOLS_HPP
