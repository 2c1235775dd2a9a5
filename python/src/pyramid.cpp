#include "pyramid.hpp"

namespace mipwarp_py {

//! A level of a Mipmap: the caller's array where it is read-only, else a copy
//! of it. The upper levels are computed from level 0 once, so writing into a
//! shared level 0 afterwards would mix a new level 0 with old upper levels; a
//! read-only array (a memory map opened for reading, a.setflags(write=False))
//! is the caller's promise not to change it, and is shared.
Image readLevel(nb::handle obj, const char *name) {
    const std::string dtype = nb::hasattr(obj, "dtype") ? text(obj.attr("dtype")) : "";
    if (dtype == "int8" || dtype == "int32" || dtype == "int64")
        throw nb::type_error(("mipwarp: Mipmap: " + std::string(name) + " must be a numpy array of dtype " + kFilteredDtypes +
                              " (a pyramid filters; a label map warps with INTER_NEAREST from the array itself), "
                              "got " + describe(obj)).c_str());
    nb::ndarray<nb::device::cpu> writable;
    return readImage(nb::try_cast(obj, writable) ? numpy().attr("array")(obj) : nb::borrow(obj), name);
}

} // namespace mipwarp_py
