// Checks of the arguments every entry point shares, each with a message that
// says what is wrong. The kernels below trust what passes them.
#include "arguments.hpp"

#include <cmath>

namespace cv {
namespace mipwarp {

void checkSource(InputArray src, const char* name, int flags) {
    if (src.empty()) CV_Error(Error::StsBadArg, format("%s is empty", name));
    const int depth = src.depth(), cn = src.channels();
    const bool labels = depth == CV_8S || depth == CV_32S;
    if (labels && flags >= 0 && interpolationOf(flags) != INTER_NEAREST)
        CV_Error(Error::BadDepth, format("%s depth %s warps only with INTER_NEAREST, as in cv2 (a label map); the "
                                         "other interpolations need CV_8U, CV_16U, CV_16S, CV_32F or CV_64F",
                                         name, depthToString(depth)));
    if (!(labels && flags >= 0) && depth != CV_8U && depth != CV_16U && depth != CV_16S && depth != CV_32F &&
        depth != CV_64F)
        CV_Error(Error::BadDepth, format("%s depth must be CV_8U, CV_16U, CV_16S, CV_32F or CV_64F, got %s", name,
                                         depthToString(depth)));
    if (cn < 1 || cn > CV_CN_MAX)
        CV_Error(Error::BadNumChannels, format("%s must have 1 to %d channels, got %d", name, CV_CN_MAX, cn));
    if (src.dims() > 2) CV_Error(Error::StsBadSize, format("%s must be a 2-D image, got %d dimensions", name, src.dims()));
}

// The reconstruction under magnification. INTER_AREA means INTER_LINEAR (the
// footprint filter is the area filter); the _EXACT variants mean their plain twins.
int interpolationOf(int flags) {
    switch (flags & INTER_MAX) {
    case INTER_NEAREST:
    case INTER_NEAREST_EXACT: return INTER_NEAREST;
    case INTER_LINEAR:
    case INTER_AREA:
    case INTER_LINEAR_EXACT: return INTER_LINEAR;
    case INTER_CUBIC: return INTER_CUBIC;
    case INTER_LANCZOS4: return INTER_LANCZOS4;
    default: CV_Error(Error::StsBadFlag, format("flags: unknown interpolation %d", flags & INTER_MAX));
    }
}

void checkParams(const WarpParams& p) {
    CV_Check(p.filter, p.filter >= FILTER_GAUSSIAN && p.filter <= FILTER_PREFILTER,
             "params.filter must be FILTER_GAUSSIAN, FILTER_TRILINEAR, FILTER_EWA or FILTER_PREFILTER");
    CV_Check(p.texels, p.texels >= 1 && p.texels <= 1024, "params.texels must be in [1, 1024]");
    CV_Check(p.alpha, std::isfinite(p.alpha) && p.alpha >= 0.f && p.alpha <= 32.f,
             "params.alpha must be a finite number in [0, 32]");
    CV_Check(p.lod, p.lod == LOD_PAPER || p.lod == LOD_AREA, "params.lod must be LOD_PAPER or LOD_AREA");
}

void checkLinearLight(const WarpParams& p, int srcType) {
    if (p.linearLight && CV_MAT_DEPTH(srcType) != CV_8U && CV_MAT_DEPTH(srcType) != CV_16U)
        CV_Error(Error::BadDepth, format("params.linearLight decodes sRGB codes, which CV_8U and CV_16U images hold; "
                                         "src is %s (a float image is linear already: warp it without linearLight)",
                                         typeToString(srcType).c_str()));
}

int borderModeOf(int borderMode) {
    const int mode = borderMode & ~BORDER_ISOLATED;
    CV_Check(borderMode,
             mode == BORDER_CONSTANT || mode == BORDER_REPLICATE || mode == BORDER_REFLECT ||
                 mode == BORDER_REFLECT_101 || mode == BORDER_WRAP || mode == BORDER_TRANSPARENT,
             "borderMode must be BORDER_CONSTANT, BORDER_REPLICATE, BORDER_REFLECT, BORDER_REFLECT_101, "
             "BORDER_WRAP or BORDER_TRANSPARENT, optionally | BORDER_ISOLATED");
    return mode;
}

} // namespace mipwarp
} // namespace cv
