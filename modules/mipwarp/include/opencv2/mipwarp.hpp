// mipwarp: antialiased perspective, affine and remap warps for OpenCV pipelines.
//
// The whole public C++ API. It depends on OpenCV's core types only; GLM and
// OpenImageIO stay inside the implementation and the sample tools.
#ifndef OPENCV_MIPWARP_HPP
#define OPENCV_MIPWARP_HPP

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <vector>

/**
@defgroup mipwarp Footprint-filtered warps on a MIPmap pyramid

cv::warpPerspective reconstructs every output pixel from a fixed 2x2, 4x4 or
8x8 neighbourhood around one point, so a homography that shrinks the image
aliases. The functions here take the same arguments but filter every output
pixel over its true footprint: the pixel's unit square mapped into the source
(a quad), read on the level of a MIPmap pyramid that holds about `texels`
texels under it, weighted by a Gaussian of the normalised distance to the
projected centre @cite Zhou2007Mipmap.

For a destination pixel with centre \f$(x, y)\f$ the footprint is the quad
\f$P_0 P_1 P_2 P_3 = M^{-1}(x \pm \tfrac12, y \pm \tfrac12)\f$ and the output is

\f[ P(x, y) = \frac{\sum_l T(l)\, W(l)}{\sum_l W(l)}, \qquad W(l) = e^{-a\, d(l)} \f]

over the texels \f$l\f$ of the chosen level inside the quad (Eqs. 2-3 of the
paper), where \f$d\f$ is 0 at the projected centre and 1 on the quad's boundary
(Eqs. 4-5). By default (LOD_AREA) each weight is also multiplied by the share of
the texel's bilinear tent that the quad covers, so that the sum is the mean of
the bilinear reconstruction over the footprint, and the level follows the
quad's area; LOD_PAPER keeps the paper's level and inside test exactly.
docs/quality.md measures both against supersampled references.

Where nothing is filtered the results are cv2's (docs/cv2_parity.md):
INTER_NEAREST copies the pixel cv::warpPerspective, cv::warpAffine or
cv::remap picks, to the bit, and magnified pixels are its interpolation.
CV_64F images are warped in double precision throughout, and a constant image
stays exactly constant in every depth.
*/

namespace cv {
namespace mipwarp {

//! @addtogroup mipwarp
//! @{

//! How each output pixel is filtered over its footprint (WarpParams::filter).
enum FootprintFilter {
    FILTER_GAUSSIAN  = 0, //!< the paper: quad footprint, weights exp(-alpha d), texel budget `texels`
    FILTER_TRILINEAR = 1, //!< classic MIPmap: bilinear on the two levels around log2 of the Jacobian's longer axis
    FILTER_EWA       = 2, //!< the smooth mode: Heckbert's elliptical weighted average of the pixel's Gaussian exp(-2 r^2) over a disc of radius 1 px, widened by the bilinear tent, on one level holding at most 4 `texels` texels (docs/quality.md: pick it for a renderer's smooth pixel, the default for the pixel's box)
    FILTER_PREFILTER = 3  //!< the cheap filter: one separable Gaussian blur of the pyramid level the call's footprint picks (at the destination's centre), sized for it, then OpenCV's interpolation of it (WarpPlan::PATH_PREFILTER; augmentation's antialiasing at about cv2's price)
};

//! How FILTER_GAUSSIAN chooses its pyramid level (WarpParams::lod).
enum LevelOfDetail {
    LOD_PAPER = 0, //!< the paper exactly: Eq. 1, floor(log2(longest bounding-box side / sqrt(texels))), and the texels whose centres lie inside the quad
    LOD_AREA  = 1  //!< the finest level whose quad covers at most `texels` texels (its area), with a bounded scan, each texel weighted by the quad's cover of its bilinear tent
};

/** @brief Options of the footprint filter, in the spirit of OpenImageIO's TextureOpt.

Every member has a default; a default-constructed WarpParams gives the
recommended filter.
*/
struct CV_EXPORTS_W_SIMPLE WarpParams {
    // The defaults in the constructor rather than beside the members: OpenCV
    // 4.6's binding generator (cv2.mipwarp) cannot read a member's initializer.
    CV_WRAP WarpParams() : filter(FILTER_GAUSSIAN), texels(32), alpha(0.0f), lod(LOD_AREA), linearLight(false) {}
    CV_PROP_RW int   filter; ///< a FootprintFilter; FILTER_GAUSSIAN by default
    CV_PROP_RW int   texels; ///< the paper's M: texels read per pixel at the chosen level, in [1, 1024], 32 by default (FILTER_EWA: 4 M per disc of radius 1 px)
    CV_PROP_RW float alpha;  ///< the paper's a in W = exp(-a d), in [0, 32]; 0 by default, the best against the pixel's box, leaves the footprint's own weights
    CV_PROP_RW int   lod;    ///< a LevelOfDetail, used by FILTER_GAUSSIAN; LOD_AREA by default
    CV_PROP_RW bool  linearLight; ///< the source is sRGB-encoded (CV_8U or CV_16U): decoded to linear light, warped and filtered there throughout (OpenCV's pixels too), encoded back with correct rounding (toLinearLight); false by default, cv2's encoded values
};

/** @brief A MIPmap pyramid of a source image: build it once, warp it many times.

Level 0 is the source itself (sharing its data, like a cv::Mat copy does);
level i+1 has size ((w_i + 1) / 2, (h_i + 1) / 2) and each of its texels is the
mean of the level-0 pixels it covers, so odd sizes keep exact weights and the
last level (1x1) is the mean of the whole image. Levels keep the source's type.
A Mipmap is immutable once built and may be shared by any number of threads.
*/
class CV_EXPORTS_W Mipmap {
public:
    /** @brief Builds the pyramid.
    @param src image of depth CV_8U, CV_16U, CV_16S, CV_32F or CV_64F with 1 to
    CV_CN_MAX channels.
    */
    CV_WRAP explicit Mipmap(InputArray src);
    /** @brief The number of levels, the source included. */
    CV_WRAP int levels() const;
    /** @brief Level i, 0 being the source. */
    CV_WRAP const Mat& level(int i) const;
    /** @brief The size of level 0. */
    CV_WRAP Size size() const;
    /** @brief The type of every level. */
    CV_WRAP int type() const;
    /** @brief Wraps a pyramid built elsewhere, such as the MIP levels of a `.tx` file made by maketx.

    The levels are shared, not copied, and their texels are taken as they are
    (a sharpened or differently filtered pyramid warps as it was made). A named
    function rather than a constructor, since a Mat converts both to InputArray
    and to std::vector<Mat>.
    @param levels level 0 first, each meeting the conditions on `src` above;
    every next level has size ((w + 1) / 2, (h + 1) / 2) of the one before and
    the same type, and the last one is 1x1. Pyramids that round odd sizes down
    (maketx for sizes that are not powers of two) do not fit and are rejected.

    In cv2.mipwarp (mipwarp built inside OpenCV) it is cv2.mipwarp.Mipmap_fromLevels,
    cv2's name for a static method: misc/python/python_mipwarp.hpp.
    */
    // Declared last: cv2's generator, which does not wrap it, would give its
    // documentation to the next member it wraps.
    static Mipmap fromLevels(const std::vector<Mat>& levels);
private:
    Mipmap() = default;
    std::vector<Mat> levels_;
};

/** @brief Applies a perspective transformation with footprint filtering.

Same arguments and conventions as cv::warpPerspective: pixel centres at
integer coordinates, `dst(x, y) = src(M^-1 (x, y))` unless `flags` has
WARP_INVERSE_MAP, in which case M itself maps destination to source.

@param src input image: CV_8U, CV_16U, CV_16S, CV_32F or CV_64F, 1 to
CV_CN_MAX channels (filtered in groups of at most 4, each channel as if alone);
may be a ROI. With INTER_NEAREST also CV_8S or CV_32S (label maps, which cv2
warps with INTER_NEAREST only).
@param dst output image of size `dsize` and the type of `src`; may be `src` itself.
@param M 3x3 CV_32F or CV_64F transformation matrix of finite numbers. It is
inverted as cv::warpPerspective inverts it (cv::invert, DECOMP_LU), so a
singular M is warped as cv2 warps it: an exactly singular one has the zero
inverse, which puts every pixel at infinity; a nearly singular one has
degenerate footprints, filtered with bounded work.
@param dsize size of the output; an empty size means the size of `src`.
@param flags the interpolation, optionally combined with WARP_INVERSE_MAP.
INTER_NEAREST is cv2's nearest-neighbour warp to the bit (its coordinate
arithmetic and ties), never filtered, so that a label map stays a label map.
INTER_LINEAR, INTER_CUBIC and INTER_LANCZOS4 reconstruct the pixels smaller
than a texel; INTER_AREA means INTER_LINEAR, since the footprint filter
already integrates the area.
@param borderMode BORDER_CONSTANT, BORDER_REPLICATE, BORDER_REFLECT,
BORDER_REFLECT_101, BORDER_WRAP (periodic over any number of periods) or
BORDER_TRANSPARENT (pixels whose centre maps outside the source are left
untouched), optionally | BORDER_ISOLATED, which changes nothing (a warp never
reads outside its source). Under BORDER_CONSTANT every texel or tap beyond the
edge takes the border value, with its weight, as in cv::remap. Under the
flags other than INTER_NEAREST (which maps every point as cv2 does), points at
or behind the line at infinity get the border value (BORDER_CONSTANT), are
left untouched (BORDER_TRANSPARENT), or get the mean of the texture (the limit
of an ever larger footprint) for the other modes.
Which side of that line is in front follows the sign of M, as for a camera
matrix K [r1 r2 t] with positive depth in front, except that a destination the
line misses is wholly in front, and under a non-periodic border the side that
holds the whole source is the front (so M and -M render alike there).
@param borderValue value used with BORDER_CONSTANT, saturated to the type;
channel c takes borderValue[c % 4], as in cv2.
@param params the footprint filter's options.
*/
CV_EXPORTS_W void warpPerspective(InputArray src, OutputArray dst, InputArray M, Size dsize,
                                  int flags = INTER_LINEAR, int borderMode = BORDER_CONSTANT,
                                  const Scalar& borderValue = Scalar(),
                                  const WarpParams& params = WarpParams());

/** @overload
@param src a pyramid built once by Mipmap, for warping one texture many times.
Under WarpParams::linearLight its level 0 is decoded and the linear pyramid
built for the call (a pyramid of encoded values averages codes, not light).
*/
CV_EXPORTS void warpPerspective(const Mipmap& src, OutputArray dst, InputArray M, Size dsize,
                                int flags = INTER_LINEAR, int borderMode = BORDER_CONSTANT,
                                const Scalar& borderValue = Scalar(),
                                const WarpParams& params = WarpParams());

/** @brief Applies an affine transformation with footprint filtering.

Same arguments and conventions as cv::warpAffine; `M` is 2x3, inverted with
cv::warpAffine's formula (a singular M has the zero inverse, which sends every
pixel to the source's origin, as in cv2). See warpPerspective for the other
parameters.
*/
CV_EXPORTS_W void warpAffine(InputArray src, OutputArray dst, InputArray M, Size dsize,
                             int flags = INTER_LINEAR, int borderMode = BORDER_CONSTANT,
                             const Scalar& borderValue = Scalar(),
                             const WarpParams& params = WarpParams());

/** @overload */
CV_EXPORTS void warpAffine(const Mipmap& src, OutputArray dst, InputArray M, Size dsize,
                           int flags = INTER_LINEAR, int borderMode = BORDER_CONSTANT,
                           const Scalar& borderValue = Scalar(),
                           const WarpParams& params = WarpParams());

/** @brief A warp's plan, computed once per call: which of its pixels are OpenCV's own warp, which the filter's.

As cv::warpPerspective tries its accelerated paths as guarded early returns
before its one invoker, a call is decided once, here: the whole call is
OpenCV's (INTER_NEAREST, cv2's copy to the bit; or every footprint holds at
most a texel, \f$|\det H| / w^3 \le 1\f$ over the destination, for the types
whose interpolation OpenCV computes as mipwarp promises it: CV_8U, CV_16U and
CV_16S, not under BORDER_TRANSPARENT), or else OpenCV's warp fills a rectangle
of the destination first, the magnified pixels and the hand-over band beside
them (footprints of up to 1.25^2 texels, where the filter blends into the
interpolation under every flag), and the footprint filter does the rest.
warpPerspective and warpAffine plan and run the plan (warpPlanned); a caller
that holds another build of OpenCV (Python's cv2) plans, warps OpenCV's part
with its own build, and then runs the plan's filter, with nothing called back.
Throws as the warp would on an invalid argument.
*/
class CV_EXPORTS WarpPlan {
public:
    //! How the call is rendered.
    enum Path {
        PATH_NEAREST, //!< INTER_NEAREST: cv2's nearest-neighbour copy, to the bit
        PATH_OPENCV,  //!< every footprint holds at most a texel: OpenCV's warp of the whole call
        PATH_FILTER,  //!< the footprint filter, after OpenCV's warp of openCVRegion() where it has one
        PATH_PREFILTER //!< FILTER_PREFILTER: OpenCV's warp of the whole call from prefilterSource()'s blurred level
    };

    /** @param srcSize, srcType the source's size and type.
    @param M, dsize, flags, borderMode, params as in warpPerspective.
    @param affine `M` is warpAffine's 2x3 matrix.
    */
    WarpPlan(Size srcSize, int srcType, InputArray M, Size dsize, int flags = INTER_LINEAR,
             int borderMode = BORDER_CONSTANT, const WarpParams& params = WarpParams(), bool affine = false);

    Path path() const { return path_; }
    //! PATH_PREFILTER's level of the pyramid (0: the source) and the
    //! Gaussian's sigma along x and y, in its texels (0: no blur).
    int prefilterLevel() const { return prefilterLevel_; }
    Vec2d prefilterSigma() const { return prefilterSigma_; }
    //! The whole call is OpenCV's own warp with its arguments as given (PATH_NEAREST or PATH_OPENCV).
    bool byOpenCV() const { return path_ == PATH_NEAREST || path_ == PATH_OPENCV; }
    Size srcSize() const { return srcSize_; }
    int srcType() const { return srcType_; }
    //! The destination's size, dsize resolved.
    Size dsize() const { return dsize_; }
    //! The destination's pixels that OpenCV's warp fills (all of them under
    //! PATH_OPENCV; under PATH_FILTER a rectangle, empty for none).
    Rect openCVRegion() const { return region_; }
    /** @brief OpenCV's warp of openCVRegion() as its own call: `M` maps the
    region's pixel (x, y) to the source (under PATH_PREFILTER to
    prefilterSource()'s level), for flags openCVFlags() (which hold
    WARP_INVERSE_MAP), the region's size and borderMode(); its first 2 rows
    where affine(). */
    Matx33d openCVMatrix() const;
    int openCVFlags() const { return interpolation_ | WARP_INVERSE_MAP; }
    //! The interpolation: INTER_NEAREST, INTER_LINEAR, INTER_CUBIC or INTER_LANCZOS4.
    int interpolation() const { return interpolation_; }
    //! The border mode, BORDER_ISOLATED removed.
    int borderMode() const { return borderMode_; }
    bool affine() const { return affine_; }
    const WarpParams& params() const { return params_; }
    //! This plan for its source decoded to linear light (linearLightType),
    //! with linearLight cleared: the same map, size, flags and border, the
    //! plan that WarpParams::linearLight runs. Its path may differ from this
    //! one's, as the paths depend on the type.
    WarpPlan inLinearLight() const;
    //! Destination to source as cv2 warps with it.
    const Matx33d& toSource() const { return toSource_; }
    //! toSource() signed so that w > 0 in front of the camera: the footprints' map.
    const Matx33d& footprintMap() const { return footprintMap_; }

private:
    Path path_;
    Size srcSize_;
    int srcType_;
    Size dsize_;
    int interpolation_, borderMode_;
    bool affine_;
    WarpParams params_;
    Matx33d toSource_, footprintMap_;
    Rect region_;
    int prefilterLevel_ = 0;
    Vec2d prefilterSigma_;

    void planPrefilter();
};

/** @brief PATH_PREFILTER's source: level prefilterLevel() of src's pyramid
blurred by a separable Gaussian of prefilterSigma(), the borders extended
under the plan's border mode (BORDER_TRANSPARENT: replicated), which OpenCV's
warp then interpolates with the plan's openCVMatrix().
@param src the plan's source, or a pyramid of it.
@param blurred the blurred level, of src's type.
@param plan a plan of PATH_PREFILTER.
@param borderValue as in warpPerspective.
*/
CV_EXPORTS void prefilterSource(InputArray src, OutputArray blurred, const WarpPlan& plan,
                                const Scalar& borderValue = Scalar());

/** @overload */
CV_EXPORTS void prefilterSource(const Mipmap& src, OutputArray blurred, const WarpPlan& plan,
                                const Scalar& borderValue = Scalar());

/** @brief Runs a plan: src warped into dst as warpPerspective (or warpAffine) with the plan's arguments.

@param src the source the plan was made for (its size and type), or a pyramid of it.
@param dst as in warpPerspective; a new destination under BORDER_TRANSPARENT starts at 0.
@param plan the call's plan.
@param borderValue as in warpPerspective.
@param regionFilled dst already holds OpenCV's warp of the plan's
openCVRegion() (the caller's own build of OpenCV warped it), so only the
filter runs; dst must then be of dsize and the source's type, and share no
memory with the source.
*/
CV_EXPORTS void warpPlanned(InputArray src, OutputArray dst, const WarpPlan& plan,
                            const Scalar& borderValue = Scalar(), bool regionFilled = false);

/** @overload */
CV_EXPORTS void warpPlanned(const Mipmap& src, OutputArray dst, const WarpPlan& plan,
                            const Scalar& borderValue = Scalar(), bool regionFilled = false);

/** @brief The type in which an sRGB-encoded image of `type` is warped under WarpParams::linearLight.

CV_16U of the same channels for a CV_8U image without alpha (16 bits of
linear light hold every 8-bit code apart, so the round trip is exact), CV_32F
otherwise: a CV_16U image, or one whose last channel is alpha (2 or 4
channels), whose colour is premultiplied in linear light.
@param type CV_8U or CV_16U, any number of channels.
*/
CV_EXPORTS int linearLightType(int type);

/** @brief Decodes an sRGB-encoded image to linear light (IEC 61966-2-1), as WarpParams::linearLight warps it.

Each colour code v of maximum V becomes \f$L(v / V)\f$ with
\f[ L(u) = u / 12.92 \;(u \le 0.04045), \qquad L(u) = \left(\frac{u + 0.055}{1.055}\right)^{2.4} \f]
by a table, scaled to 65535 in CV_16U or to 1 in CV_32F (linearLightType).
The last channel of a 2- or 4-channel image is alpha: it is scaled linearly
to [0, 1] and the colour is multiplied by it (premultiplied in linear light).
fromLinearLight inverts it exactly: fromLinearLight(toLinearLight(src)) == src
for every pixel whose alpha is not 0.
@param src CV_8U or CV_16U image.
@param dst the linear image, of linearLightType(src.type()).
*/
CV_EXPORTS void toLinearLight(InputArray src, OutputArray dst);

/** @brief A border value (as warpPerspective's borderValue, in src's codes) decoded as toLinearLight decodes a pixel.
@param value the value of each channel, channel c taking value[c % 4] as in cv2.
@param type the encoded image's type, CV_8U or CV_16U.
*/
CV_EXPORTS Scalar linearLightValue(const Scalar& value, int type);

/** @brief Encodes a linear image made by toLinearLight (and warped) back to sRGB codes, rounded to the nearest code.

Alpha (the last of 2 or 4 channels) is rounded to its code linearly and
divides the colour first (alpha 0 gives colour 0); each colour is the nearest
code to the exact encoding of its linear value (values beyond [0, 1]
saturate).
@param src the linear image, of linearLightType(type).
@param dst the encoded image, of `type`.
@param type the encoded type, CV_8U or CV_16U with src's channels.
*/
CV_EXPORTS void fromLinearLight(InputArray src, OutputArray dst, int type);

/** @brief Applies a generic geometrical transformation with footprint filtering.

Same arguments and conventions as cv::remap, \f$dst(x, y) = src(map_x(x, y), map_y(x, y))\f$,
so it takes the maps of cv::initUndistortRectifyMap, cv::fisheye::initUndistortRectifyMap
or cv::convertMaps unchanged. The maps give only the source point of each
pixel centre; the footprint's corners \f$(x \pm \tfrac12, y \pm \tfrac12)\f$ are
the means of the four map entries around them, exact for an affine map. Where
the map does not continue smoothly through a pixel (a seam, where one
neighbouring entry lies more than 4 times as far as the opposite one plus a
texel; an entry that marks an invalid pixel by a point far away or by NaN; the
map's edge) the footprint is taken from the other side, and where neither
side can be trusted the pixel is plain interpolation at its map point, as in
cv::remap. A pixel whose map entry is NaN is treated as one that maps to
infinity (see warpPerspective). INTER_NEAREST is cv::remap's, to the bit.

@param src input image: CV_8U, CV_16U, CV_16S, CV_32F or CV_64F, 1 to CV_CN_MAX
channels; may be a ROI. With INTER_NEAREST also CV_8S or CV_32S (label maps).
@param dst output image of the size of the maps and the type of `src`; may be
`src` itself, but not one of the maps.
@param map1 the x coordinates (CV_32FC1), the (x, y) points (CV_32FC2), or the
fixed-point points of cv::convertMaps (CV_16SC2, integer parts).
@param map2 the y coordinates (CV_32FC1) with a CV_32FC1 `map1`; empty with a
CV_32FC2 `map1`; with a CV_16SC2 `map1`, the CV_16UC1 subpixel index
y * INTER_TAB_SIZE + x in 1/32 of a pixel, or empty for integer points. Of
the same size as `map1`.
@param interpolation as `flags` in warpPerspective (without WARP_* flags):
INTER_NEAREST is cv::remap's copy, the others reconstruct the pixels smaller
than a texel.
@param borderMode as in warpPerspective; with BORDER_TRANSPARENT, pixels whose
map point lies outside the source are left untouched.
@param borderValue value used with BORDER_CONSTANT.
@param params the footprint filter's options.
*/
CV_EXPORTS_W void remap(InputArray src, OutputArray dst, InputArray map1, InputArray map2,
                        int interpolation, int borderMode = BORDER_CONSTANT,
                        const Scalar& borderValue = Scalar(),
                        const WarpParams& params = WarpParams());

/** @overload */
CV_EXPORTS void remap(const Mipmap& src, OutputArray dst, InputArray map1, InputArray map2,
                      int interpolation, int borderMode = BORDER_CONSTANT,
                      const Scalar& borderValue = Scalar(),
                      const WarpParams& params = WarpParams());

//! @}

} // namespace mipwarp
} // namespace cv

#endif // OPENCV_MIPWARP_HPP
