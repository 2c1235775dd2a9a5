// The signatures (help() and the stub) and the docstrings of the module's
// functions, each said once.
#ifndef MIPWARP_PY_DOCS_HPP
#define MIPWARP_PY_DOCS_HPP

#include "common.hpp"

namespace mipwarp_py {

// The array types of the signatures (and so of the stub), by what each argument accepts.
extern const std::string kLevel, kImage, kMap, kResult, kBorderValue;

//! The signature shown by help() and written to the stub: `head` (the
//! positional arguments) and the keyword-only filter options.
std::string signature(const std::string &head);
std::string warpSignature(const char *function);
//! The docstring of warpPerspective or warpAffine, after its `summary`.
std::string warpDoc(const char *summary);
std::string remapSignature();
std::string remapDoc();

} // namespace mipwarp_py

#endif
