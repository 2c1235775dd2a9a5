// Files to Mat and back through OpenImageIO. Pixels are read straight into the
// Mat that keeps them and written straight from it: no staging buffer.
#include "opencv2/mipwarp_io.hpp"

#include <OpenImageIO/imageio.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>
#include <vector>

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

namespace cv {
namespace mipwarp {
namespace io {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& message) { CV_Error(Error::StsError, message); }

// OpenImageIO's own message, on one line, without the trailing newline it may carry.
std::string oiioError(const std::string& message) {
    std::string s = message;
    for (char& c : s)
        if (c == '\n') c = ' ';
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

// libpng hands an error to OpenImageIO's handler, which returns, so libpng's
// default handler prints it too ("libpng error: IDAT: CRC error") on stderr:
// a stray line beside the tool's own message, which carries the same words.
// While a file is decoded, stderr goes to a temporary file; afterwards those
// lines are dropped and anything else is written back. One decode at a time
// per process: fd 2 is the process's.
class DecoderStderr {
public:
    DecoderStderr() : lock_(mutex()) {
        std::fflush(stderr);
        file_ = std::tmpfile();
        saved_ = file_ ? ::dup(2) : -1;
        if (saved_ >= 0) ::dup2(fileno(file_), 2);
    }
    ~DecoderStderr() {
        if (saved_ >= 0) {
            std::fflush(stderr);
            ::dup2(saved_, 2);
            ::close(saved_);
            std::rewind(file_);
            std::stringstream kept;
            char line[4096];
            while (std::fgets(line, sizeof line, file_))
                if (std::string(line).rfind("libpng error: ", 0) != 0) kept << line;
            std::fputs(kept.str().c_str(), stderr);
        }
        if (file_) std::fclose(file_);
    }
    DecoderStderr(const DecoderStderr&) = delete;
    DecoderStderr& operator=(const DecoderStderr&) = delete;

private:
    static std::recursive_mutex& mutex() {
        static std::recursive_mutex m;
        return m;
    }
    std::lock_guard<std::recursive_mutex> lock_;
    std::FILE* file_ = nullptr;
    int saved_ = -1;
};

// Unassociated colour kept as the file stores it (PNG's), not premultiplied
// in the file's 8 or 16 bits by OpenImageIO. An image of more than `maxPixels`
// pixels (0: no limit) is refused from its header, before any pixel is decoded.
std::unique_ptr<OIIO::ImageInput> openInput(const std::string& path, size_t maxPixels) {
    std::error_code ec;
    if (!fs::exists(path, ec)) fail("cannot read '" + path + "': no such file");
    if (fs::is_directory(path, ec)) fail("cannot read '" + path + "': it is a folder");
    if (fs::is_regular_file(path, ec) && fs::file_size(path, ec) == 0)
        fail("cannot read '" + path + "': the file is empty (0 bytes)");
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) fail("cannot read '" + path + "': " + oiioError(OIIO::geterror()));
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.deep) fail("cannot read '" + path + "': deep images are not supported");
    const unsigned long long pixels =
        (unsigned long long)spec.width * (unsigned long long)spec.height * (unsigned long long)std::max(1, spec.depth);
    if (maxPixels > 0 && pixels > maxPixels)
        fail(cv::format("cannot read '%s': its header says %dx%d, %llu pixels, over the limit of %zu that guards "
                        "against decompression bombs: give --max-pixels to raise it",
                        path.c_str(), spec.width, spec.height, pixels, maxPixels));
    return in;
}

// One level of the open file into a new Mat of the matching depth.
Mat readLevel(OIIO::ImageInput& in, const std::string& path, int miplevel) {
    OIIO::ImageSpec spec;
    if (!in.seek_subimage(0, miplevel, spec)) fail("cannot read '" + path + "': " + oiioError(in.geterror()));
    if (spec.depth > 1) fail("cannot read '" + path + "': volume images are not supported");
    const int depth = depthOf(spec.format);
    Mat m(spec.height, spec.width, CV_MAKETYPE(depth, spec.nchannels));
    // has_error too: a decoder's warning (libjpeg's "Premature end of JPEG
    // file") comes with pixels, made up where the file ends.
    if (!in.read_image(0, miplevel, 0, spec.nchannels, formatOf(depth), m.data, m.elemSize(), m.step[0]) ||
        in.has_error())
        fail("cannot read '" + path + "': " + oiioError(in.geterror()));
    return m;
}

ImageAlpha alphaOf(const OIIO::ImageSpec& spec) {
    ImageAlpha a;
    a.channel = spec.alpha_channel;
    a.unassociated = a.channel >= 0 && spec.get_int_attribute("oiio:UnassociatedAlpha") != 0;
    return a;
}

// The temporary writeImage renames to `target`: hidden, unique per process,
// with the same extension for writers that look at it (as python/mipwarp/tools/_io.py).
fs::path temporaryPath(const fs::path& target, long pid) {
    return target.parent_path() /
           ("." + target.stem().string() + ".part" + std::to_string(pid) + target.extension().string());
}

// A file in memory for an encoder to write, named by its /proc path: no
// encoder sees a full disk (libjpeg ends the process on a failed write, through
// its error_exit; OpenImageIO's WebP writer retries a failed write without
// end), and copyTo then reports the disk's errors in errno's words.
class MemoryFile {
public:
    MemoryFile() : fd_(::memfd_create("mipwarp-encoded", MFD_CLOEXEC)) {
        if (fd_ < 0) fail(std::string("cannot encode the image in memory: ") + std::strerror(errno));
    }
    ~MemoryFile() { ::close(fd_); }
    MemoryFile(const MemoryFile&) = delete;
    MemoryFile& operator=(const MemoryFile&) = delete;

    std::string path() const { return "/proc/self/fd/" + std::to_string(fd_); }

    // Its bytes into a new file at `target`; empty, or why not (ENOSPC: "No space left on device").
    std::string copyTo(const fs::path& target) const {
        const int out = ::open(target.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
        if (out < 0) return std::strerror(errno);
        std::vector<char> buffer(1 << 20);
        std::string why;
        for (off_t at = 0; why.empty();) {
            const ssize_t n = ::pread(fd_, buffer.data(), buffer.size(), at);
            if (n <= 0) {
                if (n < 0) why = std::strerror(errno);
                break;
            }
            for (ssize_t done = 0; done < n && why.empty();) {
                const ssize_t w = ::write(out, buffer.data() + done, (size_t)(n - done));
                if (w < 0 && errno != EINTR) why = std::strerror(errno);
                done += std::max<ssize_t>(w, 0);
            }
            at += n;
        }
        if (::close(out) != 0 && why.empty()) why = std::strerror(errno);
        return why;
    }

private:
    int fd_;
};

// fsync: the file's bytes (or a folder's entries) are on the disk, not only in the page cache.
bool flushToDisk(const fs::path& path, std::error_code& ec) {
    const int fd = ::open(path.empty() ? "." : path.c_str(), O_RDONLY);
    const bool ok = fd >= 0 && ::fsync(fd) == 0;
    if (!ok) ec.assign(errno, std::generic_category());
    if (fd >= 0) ::close(fd);
    return ok;
}

// Empty unless the file just written decodes whole, to the size written; else
// why not. `held` receives the format the file holds. Writers do not all report a failed write (OpenImageIO's PNG
// writer closes without an error after the disk filled): the last check of what the disk holds.
std::string readsBack(const fs::path& temporary, const Mat& image, OIIO::TypeDesc& held) {
    std::string why;
    try {
        const DecoderStderr quiet;
        auto in = openInput(temporary.string(), 0);
        held = in->spec().format;
        const Mat back = readLevel(*in, temporary.string(), 0);
        if (back.size() != image.size() || back.channels() != image.channels())
            why = cv::format("it reads back as %dx%dx%d", back.cols, back.rows, back.channels());
    } catch (const cv::Exception& e) {
        why = e.err;
        const std::string prefix = "cannot read '" + temporary.string() + "': ";
        if (why.rfind(prefix, 0) == 0) why = why.substr(prefix.size());
    }
    return why.empty() ? why : "the file written does not read back whole: " + why;
}

} // namespace

int depthOf(OIIO::TypeDesc format) {
    switch (format.basetype) {
    case OIIO::TypeDesc::UINT8: return CV_8U;
    case OIIO::TypeDesc::UINT16: return CV_16U;
    case OIIO::TypeDesc::DOUBLE: return CV_64F;
    default: return CV_32F;
    }
}

OIIO::TypeDesc formatOf(int depth) {
    switch (depth) {
    case CV_8U: return OIIO::TypeDesc::UINT8;
    case CV_8S: return OIIO::TypeDesc::INT8;
    case CV_16U: return OIIO::TypeDesc::UINT16;
    case CV_16S: return OIIO::TypeDesc::INT16;
    case CV_32S: return OIIO::TypeDesc::INT32;
    case CV_16F: return OIIO::TypeDesc::HALF;
    case CV_32F: return OIIO::TypeDesc::FLOAT;
    case CV_64F: return OIIO::TypeDesc::DOUBLE;
    default: CV_Error(Error::StsBadArg, format("formatOf: unknown OpenCV depth %d", depth));
    }
}

Mat asMat(OIIO::ImageBuf& buf) {
    const OIIO::ImageSpec& spec = buf.spec();
    CV_Assert(buf.initialized() && "asMat: the ImageBuf holds no image");
    void* pixels = buf.localpixels();
    CV_Assert(pixels && "asMat: the ImageBuf's pixels are not in memory (read it with force, or copy it)");
    CV_Assert(spec.depth <= 1 && "asMat: the ImageBuf is a volume");
    CV_Check(spec.nchannels, spec.nchannels >= 1 && spec.nchannels <= CV_CN_MAX,
             "asMat: too many channels for a Mat");
    int depth = -1;
    switch (spec.format.basetype) {
    case OIIO::TypeDesc::UINT8: depth = CV_8U; break;
    case OIIO::TypeDesc::INT8: depth = CV_8S; break;
    case OIIO::TypeDesc::UINT16: depth = CV_16U; break;
    case OIIO::TypeDesc::INT16: depth = CV_16S; break;
    case OIIO::TypeDesc::INT32: depth = CV_32S; break;
    case OIIO::TypeDesc::HALF: depth = CV_16F; break;
    case OIIO::TypeDesc::FLOAT: depth = CV_32F; break;
    case OIIO::TypeDesc::DOUBLE: depth = CV_64F; break;
    default: CV_Error(Error::StsUnsupportedFormat, "asMat: the ImageBuf's pixel format has no OpenCV depth");
    }
    const int type = CV_MAKETYPE(depth, spec.nchannels);
    CV_Assert(buf.pixel_stride() == (OIIO::stride_t)CV_ELEM_SIZE(type) &&
              "asMat: the ImageBuf's pixels are not packed");
    return Mat(spec.height, spec.width, type, pixels, (size_t)buf.scanline_stride());
}

OIIO::ImageBuf asImageBuf(const Mat& image) {
    CV_Assert(!image.empty() && image.dims == 2 && "asImageBuf: the image must be a non-empty 2-D Mat");
    const OIIO::ImageSpec spec(image.cols, image.rows, image.channels(), formatOf(image.depth()));
    return OIIO::ImageBuf(spec, image.data, (OIIO::stride_t)image.elemSize(), (OIIO::stride_t)image.step[0]);
}

Mat readImage(const std::string& path, OIIO::TypeDesc* format, ImageAlpha* alpha, size_t maxPixels) {
    const DecoderStderr quiet;
    auto in = openInput(path, maxPixels);
    if (format) *format = in->spec().format;
    if (alpha) *alpha = alphaOf(in->spec());
    return readLevel(*in, path, 0);
}

std::vector<Mat> readLevels(const std::string& path, OIIO::TypeDesc* format, ImageAlpha* alpha, size_t maxPixels) {
    const DecoderStderr quiet;
    auto in = openInput(path, maxPixels);
    if (format) *format = in->spec().format;
    if (alpha) *alpha = alphaOf(in->spec());
    std::vector<Mat> levels{readLevel(*in, path, 0)};
    while (in->seek_subimage(0, (int)levels.size())) levels.push_back(readLevel(*in, path, (int)levels.size()));
    return levels;
}

int mipLevels(const std::string& path) {
    const DecoderStderr quiet;
    auto in = openInput(path, 0); // the header alone: no pixel is decoded
    int n = 1;
    while (in->seek_subimage(0, n)) ++n;
    return n;
}

std::string colorSpace(const std::string& path) {
    const DecoderStderr quiet;
    return openInput(path, 0)->spec().get_string_attribute("oiio:ColorSpace");
}

Mipmap pyramidOf(const std::vector<Mat>& levels, const std::string& path) {
    if (levels.size() == 1) return Mipmap(levels[0]);
    for (size_t k = 1; k < levels.size(); ++k) {
        const Size half((levels[k - 1].cols + 1) / 2, (levels[k - 1].rows + 1) / 2);
        if (levels[k].size() != half)
            fail(cv::format("cannot use the MIP levels of '%s': level %d is %dx%d where mipwarp needs %dx%d (half of "
                        "%dx%d rounded up); maketx rounds down for sizes that are not powers of two, so make it "
                        "with 'maketx --resize', or read level 0 alone",
                        path.c_str(), (int)k, levels[k].cols, levels[k].rows, half.width, half.height,
                        levels[k - 1].cols, levels[k - 1].rows));
    }
    return Mipmap::fromLevels(levels);
}

Mipmap readMipmap(const std::string& path, OIIO::TypeDesc* format) { return pyramidOf(readLevels(path, format), path); }

AlphaStorage alphaStorage(const std::string& path) {
    const auto out = OIIO::ImageOutput::create(path);
    const std::string name = out ? out->format_name() : "";
    if (name == "png" || name == "tiff" || name == "targa") return AlphaStorage::UNASSOCIATED;
    return out && !out->supports("alpha") ? AlphaStorage::NONE : AlphaStorage::ASSOCIATED;
}

void checkWritable(const std::string& path) {
    if (!OIIO::ImageOutput::create(path))
        fail("cannot write '" + path + "': " + oiioError(OIIO::geterror()));
    std::error_code ec;
    const fs::path target(path);
    const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
    if (fs::is_directory(target, ec)) fail("cannot write '" + path + "': it is a folder");
    if (!fs::is_directory(folder, ec)) fail("cannot write '" + path + "': folder '" + folder.string() + "' does not exist");
    if (access(folder.c_str(), W_OK) != 0)
        fail("cannot write '" + path + "': folder '" + folder.string() + "' is not writable");
}

std::vector<std::string> removeStaleTemporaries(const std::string& path) {
    const fs::path target(path);
    const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
    const std::string stem = target.stem().string(), ext = target.extension().string();
    const std::regex pattern("\\.(.+)\\.part([0-9]+)(\\.[^.]*)?");
    std::vector<std::string> removed;
    std::error_code ec;
    for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
        std::smatch m;
        const std::string name = entry.path().filename().string();
        if (!std::regex_match(name, m, pattern) || m[1] != stem || m[3] != ext) continue;
        const long pid = std::stol(m[2]);
        if (::kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue; // its writer runs: not stale
        std::error_code gone;
        fs::remove(entry.path(), gone);
        removed.push_back(entry.path().string());
    }
    return removed;
}

OIIO::TypeDesc writeImage(const std::string& path, const Mat& image, OIIO::TypeDesc format) {
    checkWritable(path);
    const fs::path target(path);
    const fs::path temporary = temporaryPath(target, (long)getpid());
    const int cn = image.channels();
    OIIO::ImageSpec spec(image.cols, image.rows, cn, format == OIIO::TypeUnknown ? formatOf(image.depth()) : format);
    if (cn == 2) { // grey and alpha, as OpenImageIO reads a two-channel file
        spec.channelnames = {"Y", "A"};
        spec.alpha_channel = 1;
    }
    if (alphaStorage(path) == AlphaStorage::UNASSOCIATED) spec.attribute("oiio:UnassociatedAlpha", 1); // as given
    auto out = OIIO::ImageOutput::create(path);
    OIIO::TypeDesc held;
    // A writer that chooses its codec by the name's extension (JPEG 2000's .j2k or .jp2: to a /proc path it
    // writes nothing) writes the temporary itself, which has it, and reports a full disk as it does (as
    // python/mipwarp/tools/_io.py).
    std::optional<MemoryFile> encoded;
    if (!out || out->format_name() != std::string("jpeg2000")) encoded.emplace();
    bool ok = out && out->open(encoded ? encoded->path() : temporary.string(), spec);
    ok = ok && out->write_image(formatOf(image.depth()), image.data, (OIIO::stride_t)image.elemSize(),
                                (OIIO::stride_t)image.step[0]);
    ok = ok && out->close();
    std::string why = ok ? "" : oiioError(out ? out->geterror() : OIIO::geterror());
    if (!ok && out) out->close(); // a failed write leaves the file open
    if (ok && encoded) {
        why = encoded->copyTo(temporary);
        ok = why.empty();
    }
    // Read back (a last check of what the disk holds), flushed before the
    // rename and the folder after it, so that an output that exists is
    // complete even after a crash of the machine.
    if (ok) {
        why = readsBack(temporary, image, held);
        ok = why.empty();
    }
    std::error_code ec;
    ok = ok && flushToDisk(temporary, ec);
    if (ok) fs::rename(temporary, target, ec);
    if (ok && !ec) {
        std::error_code folder; // the rename's own durability, at best: the file is complete either way
        flushToDisk(target.parent_path(), folder);
        return held;
    }
    if (ec) why = ec.message();
    std::error_code ignored;
    fs::remove(temporary, ignored);
    fail("cannot write '" + path + "': " + why);
}

} // namespace io
} // namespace mipwarp
} // namespace cv
