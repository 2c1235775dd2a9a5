#include "opencv_interpolation.hpp"

#include <opencv2/imgproc.hpp>

namespace cv {
namespace mipwarp {

void warpRegionByOpenCV(const Mat& src, Mat& dst, const WarpPlan& plan, const Scalar& borderValue) {
    const Rect region = plan.openCVRegion();
    if (region.empty()) return;
    Mat target = dst(region);
    const Matx33d M = plan.openCVMatrix();
    const int flags = plan.openCVFlags(), border = plan.borderMode();
    if (plan.affine()) cv::warpAffine(src, target, Mat(M).rowRange(0, 2), region.size(), flags, border, borderValue);
    else cv::warpPerspective(src, target, Mat(M), region.size(), flags, border, borderValue);
}

} // namespace mipwarp
} // namespace cv
