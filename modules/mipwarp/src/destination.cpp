// The destination's allocation, with a message that names dsize where
// OpenCV's own would be wrong or unhelpful.
#include "destination.hpp"

#include <limits>

namespace cv {
namespace mipwarp {

void createDestination(OutputArray dst, Size dsize, int type, int borderMode) {
    // OpenCV's own byte count wraps around for such sizes instead of failing.
    const double bytes = (double)dsize.width * dsize.height * CV_ELEM_SIZE(type);
    if (bytes >= (double)std::numeric_limits<size_t>::max() / 2)
        CV_Error(Error::StsNoMem, format("dsize %dx%d: the destination's %.3g bytes do not fit in memory",
                                         dsize.width, dsize.height, bytes));
    const bool made = dst.empty() || dst.size() != dsize || dst.type() != type;
    try {
        dst.create(dsize, type);
    } catch (const cv::Exception& e) {
        if (e.code != Error::StsNoMem) throw;
        CV_Error(Error::StsNoMem, format("dsize %dx%d: cannot allocate the destination's %.3g bytes",
                                         dsize.width, dsize.height, bytes));
    }
    if (made && borderMode == BORDER_TRANSPARENT) dst.setTo(Scalar::all(0));
}

} // namespace mipwarp
} // namespace cv
