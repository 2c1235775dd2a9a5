// mipwarp_io: image files and OpenImageIO buffers as cv::Mat, for mipwarp's tools.
//
// A bridge of its own, outside the core library: the core depends on OpenCV
// alone, this library adds OpenImageIO. Pixels keep the file's channel order
// (RGB, RGBA: not OpenCV's BGR) and a depth that holds the file's format
// without loss, so a warp reads and writes 8-bit, 16-bit and float files alike.
// Values are as the file stores them, both ways: alpha that a PNG keeps
// unassociated is read and written unassociated, not premultiplied in 8 bits
// by OpenImageIO (which loses colour where alpha is small); the tools
// premultiply in float themselves (samples/tools.hpp).
#ifndef OPENCV_MIPWARP_IO_HPP
#define OPENCV_MIPWARP_IO_HPP

#include <opencv2/mipwarp.hpp>

#include <OpenImageIO/imagebuf.h>

#include <string>
#include <vector>

namespace cv {
namespace mipwarp {
namespace io {

/** @brief The OpenCV depth that holds pixels of an OpenImageIO format.

uint8 and uint16 keep their integers (CV_8U, CV_16U); half and float become
CV_32F, double CV_64F; the other formats (signed or 32-bit integers) become
CV_32F, normalised the way OpenImageIO converts them.
*/
int depthOf(OIIO::TypeDesc format);

//! The OpenImageIO format of an OpenCV depth (CV_8U is uint8, CV_32F float, ...).
OIIO::TypeDesc formatOf(int depth);

/** @brief A Mat header over an ImageBuf's pixels: no copy.

@param buf an ImageBuf holding its pixels in memory (not backed by an
ImageCache), of a format with an OpenCV depth (not half), 2-D, with up to
CV_CN_MAX channels. It must outlive the Mat, which writes through to it.
*/
Mat asMat(OIIO::ImageBuf& buf);

/** @brief An ImageBuf over a Mat's pixels: no copy, strides kept (a ROI works).

@param image a 2-D Mat; it must outlive the ImageBuf, which writes through to it.
*/
OIIO::ImageBuf asImageBuf(const Mat& image);

//! Where a file's alpha channel is, and whether the file keeps colour apart from it.
struct ImageAlpha {
    int channel = -1;          //!< the alpha channel's index, -1 for none
    bool unassociated = false; //!< colour is stored unassociated (PNG, Targa, TIFF marked so), not premultiplied
};

/** @brief The tools' default limit on the pixels of an image they read:
16384 x 16384 (2^28), the largest source they are measured on, as Pillow's
MAX_IMAGE_PIXELS guards its decoder (theirs: 2^30 / 12, about 9459 x 9459).
*/
constexpr size_t kMaxPixels = size_t(1) << 28;

/** @brief Reads level 0 of a file's first subimage straight into a new Mat.

@param path any file OpenImageIO reads.
@param format if given, receives the file's pixel format (to write results
back in the same one: half stays half though it is read as CV_32F).
@param alpha if given, receives the alpha channel and how colour is stored with it.
@return all channels, in the file's order, with depth depthOf(file format),
the values as stored: colour unassociated where the file keeps it so (`alpha`
says), premultiplied where the file stores it premultiplied (OpenEXR).
@throws cv::Exception with a one-line message if the file is missing, empty or
unreadable, or decodes with an error or a decoder's warning of missing data (a
truncated JPEG, PNG or TIFF): the message carries the decoder's words. The
decoder's own lines on stderr (libpng prints `libpng error: ...` as it reports
the error to OpenImageIO) are not printed: the message has their words.
Throws too, before any pixel is decoded, where the header claims more than
`maxPixels` pixels (width x height x depth): a decompression bomb, a small file
whose header claims a huge image, is refused from its header alone.
@param maxPixels the largest image read, in pixels; 0 for no limit.
*/
Mat readImage(const std::string& path, OIIO::TypeDesc* format = nullptr, ImageAlpha* alpha = nullptr,
              size_t maxPixels = kMaxPixels);

/** @brief Every MIP level of a file's first subimage (one for a plain image), as readImage reads level 0. */
std::vector<Mat> readLevels(const std::string& path, OIIO::TypeDesc* format = nullptr, ImageAlpha* alpha = nullptr,
                            size_t maxPixels = kMaxPixels);

/** @brief A pyramid of a file's levels: built from level 0 where there is one,
else the levels as they are (Mipmap::fromLevels).
@param path the file the levels came from, for the message.
@throws cv::Exception if the levels round odd sizes down, as maketx does for
sizes that are not powers of two (make it with `maketx --resize`, or read
level 0 alone with readImage).
*/
Mipmap pyramidOf(const std::vector<Mat>& levels, const std::string& path);

/** @brief Reads a file as a pyramid: pyramidOf(readLevels(path)).

A MIPmapped file (a `.tx` made by maketx, a tiled TIFF or EXR with MIP levels)
gives its levels to Mipmap::fromLevels as they are; a file with one level is
read by readImage and the Mipmap built from it. Unassociated colour is
filtered as it is stored: premultiply it first where alpha matters (the tools do).
*/
Mipmap readMipmap(const std::string& path, OIIO::TypeDesc* format = nullptr);

//! The number of MIP levels of a file's first subimage (1 for a plain image).
int mipLevels(const std::string& path);

//! The colour space a file's metadata names (OpenImageIO's "oiio:ColorSpace":
//! "sRGB", "srgb_rec709_scene", "Linear", ...), "" where it names none.
std::string colorSpace(const std::string& path);

/** @brief Throws unless `path` can receive an image: a writer for its
extension exists and its folder does. Call it before long work.
*/
void checkWritable(const std::string& path);

//! How a file format keeps alpha (alphaStorage).
enum class AlphaStorage {
    NONE,         //!< no alpha channel (JPEG): hand writeImage colour alone
    ASSOCIATED,   //!< colour premultiplied (OpenEXR), or converted by OpenImageIO's writer: hand it premultiplied
    UNASSOCIATED  //!< colour apart from alpha, stored as given (PNG, TIFF, Targa): hand it unassociated
};

/** @brief How the format of `path` keeps alpha: UNASSOCIATED where the file
stores colour apart from alpha and OpenImageIO's writer stores it as given
when told so (PNG, TIFF, Targa), NONE where the writer has no alpha (JPEG),
ASSOCIATED otherwise (OpenEXR; OpenImageIO converts for the formats it knows
to store colour unassociated). writeImage writes the pixels as they are.
*/
AlphaStorage alphaStorage(const std::string& path);

/** @brief Writes an image file atomically and durably.

The file is encoded into memory (a memfd), then its bytes are copied to a
hidden temporary file beside `path` (.STEM.partPID.EXT), flushed to disk (fsync), renamed to `path` and the folder flushed, so an
output that exists is complete; on any failure the temporary is removed, so a
failed write leaves no partial file. No encoder writes to the disk itself,
so a full disk fails every format alike, with errno's words ("No space left on
device"): libjpeg would end the process on a failed write and OpenImageIO's
WebP writer retries one without end.
@param path the output; its extension chooses the format.
@param image 2-D Mat, channels in file order (see readImage); alpha in the
last channel, colour as alphaStorage(path) says.
@param format the file's pixel format; TypeUnknown means formatOf(image.depth()).
Values convert as OpenImageIO converts them (a CV_8U image written as float
is scaled to [0, 1]).
@return the format the file holds: the file format's nearest where it has not
`format` (JPEG stores uint8).
*/
OIIO::TypeDesc writeImage(const std::string& path, const Mat& image, OIIO::TypeDesc format = OIIO::TypeUnknown);

/** @brief Removes the temporaries writeImage left for `path` in a run that was
killed: files of its pattern (.STEM.partPID.EXT, no other) whose process no
longer runs on this machine.
@return the paths removed.
*/
std::vector<std::string> removeStaleTemporaries(const std::string& path);

} // namespace io
} // namespace mipwarp
} // namespace cv

#endif // OPENCV_MIPWARP_IO_HPP
