// Images of more than 4 channels, which the pyramid builds channel by channel
// and the filters warp in groups of at most 4 channels (every channel is
// computed alone, so the grouping changes no result).
#ifndef MIPWARP_CHANNELS_HPP
#define MIPWARP_CHANNELS_HPP

#include "precomp.hpp"

#include <vector>

namespace cv {
namespace mipwarp {

//! Copies channels fromFirst .. fromFirst + n - 1 of `from` into channels
//! toFirst .. toFirst + n - 1 of `to`, an image of the same size and depth.
inline void copyChannels(const Mat& from, int fromFirst, Mat& to, int toFirst, int n) {
    std::vector<int> pairs;
    for (int i = 0; i < n; ++i) pairs.insert(pairs.end(), {fromFirst + i, toFirst + i});
    mixChannels(&from, 1, &to, 1, pairs.data(), n);
}

} // namespace mipwarp
} // namespace cv

#endif
