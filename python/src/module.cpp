// Python bindings of mipwarp (nanobind): numpy arrays in and out, with the
// argument order, keywords and constants of cv2.warpPerspective. The module:
// its constants, enums, Mipmap, functions, and the C++ core's errors in
// Python's words (the rest by job: common.hpp).
#include "cv2_bridge.hpp"
#include "docs.hpp"
#include "linear_light.hpp"
#include "pyramid.hpp"
#include "warps.hpp"

#include <sstream>
#include <utility>
#include <vector>

using namespace nb::literals;
using namespace mipwarp_py;

namespace {

// cv2's values, read from the same OpenCV headers cv2 is built from.
#define MIPWARP_CONSTANT(scope, name) std::pair<const char *, int>(#name, (int)scope::name)
const std::pair<const char *, int> kConstants[] = {
    MIPWARP_CONSTANT(cv, INTER_NEAREST),       MIPWARP_CONSTANT(cv, INTER_LINEAR),
    MIPWARP_CONSTANT(cv, INTER_CUBIC),         MIPWARP_CONSTANT(cv, INTER_AREA),
    MIPWARP_CONSTANT(cv, INTER_LANCZOS4),      MIPWARP_CONSTANT(cv, INTER_LINEAR_EXACT),
    MIPWARP_CONSTANT(cv, INTER_NEAREST_EXACT), MIPWARP_CONSTANT(cv, WARP_INVERSE_MAP),
    MIPWARP_CONSTANT(cv, BORDER_CONSTANT),     MIPWARP_CONSTANT(cv, BORDER_REPLICATE),
    MIPWARP_CONSTANT(cv, BORDER_REFLECT),      MIPWARP_CONSTANT(cv, BORDER_WRAP),
    MIPWARP_CONSTANT(cv, BORDER_REFLECT_101),  MIPWARP_CONSTANT(cv, BORDER_REFLECT101),
    MIPWARP_CONSTANT(cv, BORDER_DEFAULT),      MIPWARP_CONSTANT(cv, BORDER_TRANSPARENT),
};
#undef MIPWARP_CONSTANT

//! The core's message in Python words: its first line, the filter options named
//! as the keywords they are here (the C++ API's params.texels is texels=), and
//! the value CV_Check reports on its last line ("'p.texels' is 0"), as numpy
//! and cv2's Python-side checks say what they got. The C++ message spans
//! "<what>:", the expression, "where" and the value, each line quoted with "> ".
std::string pythonMessage(const std::string &err) {
    std::vector<std::string> lines;
    std::istringstream in(err);
    for (std::string line; std::getline(in, line);) lines.push_back(line.substr(line.rfind("> ", 0) == 0 ? 2 : 0));
    if (lines.empty()) return err;
    std::string first = lines.front();
    if (lines.size() > 1 && !first.empty() && first.back() == ':') first.pop_back();
    if (first.rfind("params.", 0) == 0) first.erase(0, 7);
    const std::string &last = lines.back();
    const size_t is = last.find("' is ");
    if (lines.size() > 1 && is != std::string::npos) first += ", got " + last.substr(is + 5);
    return first;
}

//! warpPerspective or warpAffine, `call`, as the module's `function`.
void defineWarp(nb::module_ &m, const char *function, decltype(&warpPerspective) call, const char *summary) {
    // None is let through to the argument readers, whose messages are clearer than nanobind's.
    m.def(function, call, "src"_a.none(), "M"_a.none(), "dsize"_a.none(), "dst"_a.none() = nb::none(),
          "flags"_a.none() = (int)cv::INTER_LINEAR, "borderMode"_a.none() = (int)cv::BORDER_CONSTANT,
          "borderValue"_a.none() = 0,
          "kwargs"_a, nb::sig(warpSignature(function).c_str()), warpDoc(summary).c_str());
}

} // namespace

NB_MODULE(_mipwarp, m) {
    m.doc() = "The compiled core of mipwarp; import mipwarp instead.";
    loadCv2(m); // before any client can put mipwarp's warps in cv2's place

    // Type problems are caught above, before the core runs; what the core
    // rejects is a value (flags, border, M not finite, an option out of range),
    // or a label map's depth under a filtering interpolation (a dtype).
    nb::register_exception_translator([](const std::exception_ptr &p, void *) {
        try {
            std::rethrow_exception(p);
        } catch (const cv::Exception &e) {
            const std::string message = "mipwarp: " + pythonMessage(e.err);
            PyErr_SetString(e.code == cv::Error::StsNoMem  ? PyExc_MemoryError
                            : e.code == cv::Error::BadDepth ? PyExc_TypeError
                                                            : PyExc_ValueError,
                            message.c_str());
        }
    });

    for (const auto &[name, value] : kConstants) m.attr(name) = value;
    // The filter options' constants as enums of their own (int subclasses, so
    // that an int works as well), exported to the module as cv2 exports its own.
    nb::enum_<mw::FootprintFilter>(m, "FootprintFilter", nb::is_arithmetic(),
                                   "How each output pixel is filtered over its footprint (the filter keyword).")
        .value("FILTER_GAUSSIAN", mw::FILTER_GAUSSIAN, "the paper: quad footprint, weights exp(-alpha d)")
        .value("FILTER_TRILINEAR", mw::FILTER_TRILINEAR, "classic MIPmap: bilinear on the two levels around the footprint")
        .value("FILTER_EWA", mw::FILTER_EWA, "the smooth mode: elliptical weighted average of the pixel's Gaussian")
        .value("FILTER_PREFILTER", mw::FILTER_PREFILTER,
               "the cheap filter: one Gaussian blur of the level the call's footprint picks, then cv2's interpolation")
        .export_values();
    nb::enum_<mw::LevelOfDetail>(m, "LevelOfDetail", nb::is_arithmetic(),
                                 "How FILTER_GAUSSIAN chooses its pyramid level (the lod keyword).")
        .value("LOD_PAPER", mw::LOD_PAPER, "the paper exactly: Eq. 1 and the texels whose centres lie inside the quad")
        .value("LOD_AREA", mw::LOD_AREA, "the finest level whose quad covers at most texels texels, by its area")
        .export_values();

    nb::class_<Pyramid>(m, "Mipmap", R"(A MIPmap pyramid of an image: build it once, warp it many times.

Level 0 is a copy of the source array, or the array itself where it is
read-only (a.setflags(write=False), a memory map opened for reading): the upper
levels are made from it once, so a level 0 that changed later would not match
them. Level i+1 halves level i, rounding up, down to 1x1.
A Mipmap is immutable and may be shared by any number of threads.)")
        .def(
            "__init__", [](Pyramid *self, nb::handle src) { new (self) Pyramid(readLevel(src, "src")); }, "src"_a,
            nb::sig(("def __init__(self, src: " + kLevel + ") -> None").c_str()),
            "Builds the pyramid of src, a (h, w) or (h, w, c) array (c = 1..512) of dtype uint8, uint16, int16, "
            "float32 or float64. The work runs with the GIL released.")
        .def_static("fromLevels", &Pyramid::fromLevels, "levels"_a,
                    nb::sig(("def fromLevels(levels: collections.abc.Sequence[" + kLevel + "]) -> Mipmap").c_str()),
                    R"(Wraps a pyramid made elsewhere, such as the MIP levels of a .tx file made by maketx.

levels: level 0 first, each an array as Mipmap(src) takes; every next level
    is ((w + 1) // 2, (h + 1) // 2) of the one before, of the same dtype and
    channels, and the last one is 1x1 (maketx rounds odd sizes down: such a
    pyramid is rejected). Each level is copied, or shared where the array is
    read-only, as in Mipmap(src); its texels are used as they are.
Raises TypeError for an argument that is not a sequence of arrays of a
supported dtype, ValueError for levels whose sizes or types do not fit.)")
        .def_prop_ro(
            "levels", [](const Pyramid &p) { return p.mipmap.levels(); },
            "The number of levels, the source included.")
        .def(
            "level",
            [](const Pyramid &p, int i) { return p.levelArray(i); },
            "i"_a, nb::sig(("def level(self, i: int) -> " + kResult).c_str()),
            "Level i (0 being the source) as a read-only array of the source's dtype and channel layout, "
            "sharing the pyramid's memory.");

    defineWarp(m, "warpPerspective", &warpPerspective,
               "Applies a perspective transformation (3x3 M) with footprint filtering.");
    defineWarp(m, "warpAffine", &warpAffine, "Applies an affine transformation (2x3 M) with footprint filtering.");

    m.def("remap", &remap, "src"_a.none(), "map1"_a.none(), "map2"_a.none(), "interpolation"_a.none(),
          "dst"_a.none() = nb::none(), "borderMode"_a.none() = (int)cv::BORDER_CONSTANT, "borderValue"_a.none() = 0,
          "kwargs"_a, nb::sig(remapSignature().c_str()), remapDoc().c_str());

    defineLinearLight(m);

    m.def("setNumThreads", &cv::setNumThreads, "nthreads"_a,
          "Sets the number of threads of mipwarp's own OpenCV thread pool (not cv2's, which is a separate "
          "copy of OpenCV). nthreads means what it means to cv2.setNumThreads: 0 disables threading, a "
          "negative value restores the default.");
    m.def("getNumThreads", &cv::getNumThreads,
          "The number of threads of mipwarp's own OpenCV thread pool (see setNumThreads).");
}