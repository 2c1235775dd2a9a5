// mipwarp.Mipmap: the C++ pyramid and the arrays its levels share.
#ifndef MIPWARP_PY_PYRAMID_HPP
#define MIPWARP_PY_PYRAMID_HPP

#include "arrays.hpp"

#include <vector>

namespace mipwarp_py {

//! A level of a Mipmap: the caller's array where it is read-only, else a copy
//! of it. The upper levels are computed from level 0 once, so writing into a
//! shared level 0 afterwards would mix a new level 0 with old upper levels; a
//! read-only array (a memory map opened for reading, a.setflags(write=False))
//! is the caller's promise not to change it, and is shared.
Image readLevel(nb::handle obj, const char *name);

//! mipwarp.Mipmap: the C++ pyramid and the arrays its levels share (level 0
//! alone, unless the levels were given).
struct Pyramid {
    Image source;
    std::vector<Image> given; //!< every level of fromLevels, level 0 included
    mw::Mipmap mipmap;

    explicit Pyramid(Image image) : source(std::move(image)), mipmap(build(source.mat)) {}

    //! Level i as a read-only array that keeps its pixels alive by itself: a
    //! copy of the level's cv::Mat header (the pyramid's memory is reference
    //! counted) and, for a level taken from the caller, the caller's array. Not
    //! by the Mipmap: a Mipmap made of another one's levels held it through them
    //! and nanobind found the other one alive at exit ("leaked 1 instances",
    //! tests/python/test_mipmap_ownership.py).
    nb::object levelArray(int i) const {
        struct Pixels {
            cv::Mat mat;
            nb::ndarray<nb::ro, nb::device::cpu> array;
        };
        const cv::Mat &level = mipmap.level(i); // checks i
        const Image *taken = i == 0 ? &source : (size_t)i < given.size() ? &given[i] : nullptr;
        auto *kept = new Pixels{level, taken ? taken->array : nb::ndarray<nb::ro, nb::device::cpu>()};
        nb::capsule owner(kept, [](void *p) noexcept { delete static_cast<Pixels *>(p); });
        return toArray<nb::ro>(kept->mat, source.hasChannelAxis, owner);
    }

    static mw::Mipmap build(const cv::Mat &src) {
        nb::gil_scoped_release release;
        return mw::Mipmap(src);
    }

    //! Mipmap.fromLevels: the arrays as they are, checked by the C++ core.
    static Pyramid fromLevels(nb::handle levels) {
        // An array is a sequence of its rows, which would be taken for levels.
        if (!PySequence_Check(levels.ptr()) || PyUnicode_Check(levels.ptr()) || nb::hasattr(levels, "dtype"))
            throw nb::type_error(("mipwarp: levels must be a sequence of arrays, level 0 first (Mipmap(src) builds "
                                  "the pyramid of one image), got " + describe(levels)).c_str());
        std::vector<Image> images;
        std::vector<cv::Mat> mats;
        for (size_t i = 0, n = nb::len(levels); i < n; ++i) {
            images.push_back(readLevel(levels[i], ("levels[" + std::to_string(i) + "]").c_str()));
            mats.push_back(images.back().mat);
        }
        return Pyramid(std::move(images), mw::Mipmap::fromLevels(mats));
    }

private:
    Pyramid(std::vector<Image> levels, mw::Mipmap pyramid)
        : source(levels.front()), given(std::move(levels)), mipmap(std::move(pyramid)) {}
};

} // namespace mipwarp_py

#endif
