#include "border.hpp"

#include "precomp.hpp"

namespace cv {
namespace mipwarp {

int borderIndexOutside(int i, int n, int mode) {
    switch (mode) {
    case BORDER_CONSTANT: return -1;
    case BORDER_WRAP: {
        const int r = i % n;
        return r < 0 ? r + n : r;
    }
    case BORDER_REFLECT: { // fedcba|abcdefgh|hgfedcb
        const int period = 2 * n;
        int r = i % period;
        if (r < 0) r += period;
        return r < n ? r : period - 1 - r;
    }
    case BORDER_REFLECT_101: { // gfedcb|abcdefgh|gfedcba
        if (n == 1) return 0;
        const int period = 2 * n - 2;
        int r = i % period;
        if (r < 0) r += period;
        return r < n ? r : period - r;
    }
    default: // BORDER_REPLICATE, BORDER_TRANSPARENT
        return i < 0 ? 0 : n - 1;
    }
}

} // namespace mipwarp
} // namespace cv
