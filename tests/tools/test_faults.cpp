// mipwarp_rectify (and the bridge under it) facing what users' files and
// command lines do to it: inputs cut short or corrupt, an output that is the
// input or exists already, temporaries left by a killed run, and options
// written --name=value as the Python twins take them.
#include "tool_testing.hpp"

#include <unistd.h>

namespace mipwarp_tools {
namespace {

namespace io = cv::mipwarp::io;

const char* const kCorners = " --corners 1,1,30,2,29,20,2,21";

class Faults : public Scratch {
protected:
    //! A good file of `name`'s format, cut to its first third (or emptied).
    void truncated(const std::string& name, size_t keepNumerator = 1) {
        io::writeImage(path("whole_" + name), pattern({32, 24}, CV_8UC3));
        const std::string whole = slurp(path("whole_" + name));
        std::filesystem::remove(path("whole_" + name));
        std::ofstream(path(name), std::ios::binary) << whole.substr(0, whole.size() * keepNumerator / 3);
    }
};

TEST_F(Faults, AnInputCutShortFailsInTheDecodersWordsAndWritesNothing) {
    truncated("cut.jpg");
    truncated("cut.png");
    truncated("cut.tif");
    truncated("empty.png", 0);
    // A flipped byte in a PNG's pixels: a bad CRC. Noise, so that the middle of the file is in them.
    cv::Mat noise(24, 32, CV_8UC3);
    cv::RNG(7).fill(noise, cv::RNG::UNIFORM, 0, 256);
    io::writeImage(path("whole.png"), noise);
    std::string bytes = slurp(path("whole.png"));
    std::filesystem::remove(path("whole.png"));
    bytes[bytes.size() / 2] ^= 0xFF;
    std::ofstream(path("crc.png"), std::ios::binary) << bytes;
    const std::pair<const char*, const char*> cases[] = {{"cut.jpg", "Premature end of JPEG file"},
                                                         {"cut.png", "hit end of file"},
                                                         {"crc.png", "PNG read error: IDAT: "},
                                                         {"cut.tif", "Read error"},
                                                         {"empty.png", "the file is empty (0 bytes)"}};
    for (const auto& c : cases) {
        const Outcome r = run(MIPWARP_RECTIFY, path(c.first) + " " + path("out.png") + kCorners, dir_);
        EXPECT_EQ(r.code, 1) << c.first;
        EXPECT_EQ(r.err.rfind("mipwarp_rectify: error: cannot read '" + path(c.first) + "': ", 0), 0u) << r.err;
        EXPECT_NE(r.err.find(c.second), std::string::npos) << r.err;
        // Once, in the tool's words: not also libpng's own "libpng error: ..." line.
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
    EXPECT_EQ(listing(), (std::vector<std::string>{"crc.png", "cut.jpg", "cut.png", "cut.tif", "empty.png"}));
}

TEST_F(Faults, TheInputIsNeverTheOutputAndAnExistingOutputNeedsOverwrite) {
    io::writeImage(path("in.png"), pattern({32, 24}, CV_8UC3));
    const std::string before = slurp(path("in.png"));
    for (const char* extra : {"", " --overwrite"}) {
        const Outcome r = run(MIPWARP_RECTIFY, path("in.png") + " " + dir_.string() + "/./in.png --size 10x10" +
                                                   kCorners + extra, dir_);
        EXPECT_EQ(r.code, 1);
        EXPECT_NE(r.err.find("is the input: the tools never overwrite their input"), std::string::npos) << r.err;
    }
    EXPECT_EQ(slurp(path("in.png")), before);
    io::writeImage(path("out.png"), pattern({4, 4}, CV_8UC3));
    const Outcome refused = run(MIPWARP_RECTIFY, path("in.png") + " " + path("out.png") + kCorners, dir_);
    EXPECT_EQ(refused.code, 1);
    EXPECT_NE(refused.err.find("the output '" + path("out.png") + "' exists: give --overwrite to replace it"),
              std::string::npos) << refused.err;
    EXPECT_EQ(io::readImage(path("out.png")).size(), cv::Size(4, 4));
    const Outcome replaced = run(MIPWARP_RECTIFY, path("in.png") + " " + path("out.png") + kCorners + " --overwrite",
                                 dir_);
    EXPECT_EQ(replaced.code, 0) << replaced.err;
    EXPECT_EQ(io::readImage(path("out.png")).size(), cv::Size(30, 20));
}

TEST_F(Faults, AKilledRunsTemporariesAreRemovedAndNoOtherFile) {
    io::writeImage(path("in.png"), pattern({32, 24}, CV_8UC3));
    // A pid no process has: a child that has exited and been waited for.
    const pid_t dead = fork();
    if (dead == 0) _exit(0);
    waitpid(dead, nullptr, 0);
    const std::string stale = ".out.part" + std::to_string(dead) + ".png";
    const std::string live = ".out.part" + std::to_string(getpid()) + ".png";
    for (const std::string& name : {stale, live, std::string(".out.partial.png"),
                                    ".other.part" + std::to_string(dead) + ".png"})
        std::ofstream(path(name)) << "x";
    const Outcome r = run(MIPWARP_RECTIFY, path("in.png") + " " + path("out.png") + kCorners, dir_);
    EXPECT_EQ(r.code, 0) << r.err;
    const std::vector<std::string> want = {".other.part" + std::to_string(dead) + ".png", ".out.partial.png", live,
                                           "in.png", "out.png"};
    std::vector<std::string> sorted = want;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(listing(), sorted);
}

TEST_F(Faults, AnOptionsValueMayJoinItWithAnEqualsSignAndStartWithAMinus) {
    io::writeImage(path("in.png"), pattern({32, 24}, CV_8UC3));
    const Outcome joined = run(MIPWARP_RECTIFY, path("in.png") + " " + path("a.png") +
                                                    " --corners=-1,1,30,2,29,20,2,21 --border-value=-0.5", dir_);
    EXPECT_EQ(joined.code, 0) << joined.err;
    const Outcome apart = run(MIPWARP_RECTIFY, path("in.png") + " " + path("b.png") +
                                                   " --corners -1,1,30,2,29,20,2,21 --border-value -0.5", dir_);
    EXPECT_EQ(apart.code, 0) << apart.err;
    EXPECT_EQ(maxDifference(io::readImage(path("a.png")), io::readImage(path("b.png"))), 0.0);
}

// The twins' reports agree: the levels the file holds (not the pyramid's), and
// the format the output holds where the file format cannot hold --depth.
TEST_F(Faults, TheReportSaysTheLevelsInTheFileAndTheFormatWritten) {
    io::writeImage(path("in.png"), pattern({32, 24}, CV_8UC3));
    const Outcome r = run(MIPWARP_RECTIFY, path("in.png") + " " + path("out.jpg") + kCorners + " --depth float", dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("3 channels, uint8, 1 MIP level in the file\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("out.jpg: 30x20, uint8 (the file format cannot hold float)\n"), std::string::npos) << r.out;
}

// A reader that left (`| head -0`) before the report: the image is written, the
// exit code 0, nothing on stderr. The pipe's read end is closed before the
// tool starts, so every write to stdout fails (EPIPE), whatever the timing.
TEST_F(Faults, AReaderThatLeavesIsNoError) {
    io::writeImage(path("in.png"), pattern({32, 24}, CV_8UC3));
    int ends[2];
    ASSERT_EQ(pipe(ends), 0);
    close(ends[0]);
    const std::string command = std::string(MIPWARP_RECTIFY) + " " + path("in.png") + " " + path("out.png") + kCorners +
                                " 2>" + path("stderr.txt");
    const pid_t child = fork();
    if (child == 0) {
        dup2(ends[1], 1);
        execl("/bin/sh", "sh", "-c", command.c_str(), (char*)nullptr);
        _exit(127);
    }
    close(ends[1]);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status; // not killed by SIGPIPE
    EXPECT_EQ(slurp(path("stderr.txt")), "");
    EXPECT_EQ(io::readImage(path("out.png")).size(), cv::Size(30, 20));
}

// A disk that fills: a tmpfs of two pages in a mount namespace of the test's
// own (root only, as .ci/wheel-test.sh hides libraries), one page taken. Every
// format the tools write fails alike, on one line in errno's words, with no
// partial file: JPEG too, whose libjpeg ended the process on a failed write
// (leaving an empty temporary), and WebP, whose writer retried without end.
TEST_F(Faults, AFullDiskFailsTheWriteInEveryFormatAndLeavesNothing) {
    if (geteuid() != 0 || std::system("unshare --mount --propagation private true 2>/dev/null") != 0)
        GTEST_SKIP() << "needs root and unshare for a private mount";
    cv::Mat noise(128, 128, CV_8UC3); // no format packs noise into the page left
    cv::RNG(11).fill(noise, cv::RNG::UNIFORM, 0, 256);
    io::writeImage(path("in.png"), noise);
    std::filesystem::create_directories(path("disk"));
    std::vector<std::string> formats;
    for (const char* ext : {"png", "jpg", "tif", "exr", "webp"})
        if (OIIO::ImageOutput::create(std::string("x.") + ext)) formats.push_back(ext);
    std::string script = "mount -t tmpfs -o size=8k none " + path("disk") + " && head -c 7000 /dev/zero >" +
                         path("disk/fill") + " && for ext in";
    for (const std::string& ext : formats) script += " " + ext;
    const std::string identity = " --corners -0.5,-0.5,127.5,-0.5,127.5,127.5,-0.5,127.5 --size 128x128";
    script += "; do " MIPWARP_RECTIFY " " + path("in.png") + " " + path("disk/out.$ext") + identity +
              " 2>>" + path("errors") + "; echo \"$ext $?\"; done; " MIPWARP_PLANE " " + path("in.png") + " " +
              path("disk/plane.jpg") + " --size 128x80 2>>" + path("errors") + "; echo \"plane $?\"; ls -a " +
              path("disk");
    const Outcome r = run("unshare --mount --propagation private bash -c", "'" + script + "'", dir_);
    std::string codes, lines;
    for (const std::string& ext : formats) {
        codes += ext + " 1\n";
        lines += "mipwarp_rectify: error: cannot write '" + path("disk/out." + ext) + "': No space left on device\n";
    }
    EXPECT_EQ(r.out, codes + "plane 1\n.\n..\nfill\n"); // no output, no temporary
    EXPECT_EQ(slurp(path("errors")), lines + "mipwarp_plane: error: cannot write '" + path("disk/plane.jpg") +
                                         "': No space left on device\n");
}

// The CRC of a PNG chunk (ISO 3309, as zlib's crc32), for a header rewritten by hand.
uint32_t pngCrc(const std::string& bytes) {
    uint32_t c = 0xFFFFFFFFu;
    for (unsigned char b : bytes) {
        c ^= b;
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return ~c;
}

// A decompression bomb: a PNG of one pixel whose header (IHDR, its CRC fixed)
// claims 50000x50000. Refused from the header, in the limit's words, not the
// decoder's ("Not enough image data"): no pixel was decoded.
TEST_F(Faults, AHeaderClaimingTooManyPixelsIsRefusedBeforeDecoding) {
    io::writeImage(path("one.png"), cv::Mat(1, 1, CV_8UC1, cv::Scalar(9)));
    std::string png = slurp(path("one.png"));
    const auto big = [](uint32_t v) { return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; };
    png.replace(16, 8, big(50000) + big(50000));      // IHDR's width and height, after the signature and its length
    png.replace(29, 4, big(pngCrc(png.substr(12, 17)))); // the CRC of "IHDR" and its 13 bytes
    std::ofstream(path("bomb.png"), std::ios::binary) << png;
    const std::string why = "cannot read '" + path("bomb.png") + "': its header says 50000x50000, 2500000000 pixels, "
                            "over the limit of ";
    const Outcome rectify = run(MIPWARP_RECTIFY, path("bomb.png") + " " + path("out.png") + kCorners, dir_);
    EXPECT_EQ(rectify.code, 1);
    EXPECT_EQ(rectify.err, "mipwarp_rectify: error: " + why + "268435456 that guards against decompression bombs: "
                           "give --max-pixels to raise it\n");
    const Outcome plane =
        run(MIPWARP_PLANE, path("bomb.png") + " " + path("out.png") + " --max-pixels 2499999999", dir_);
    EXPECT_EQ(plane.err.rfind("mipwarp_plane: error: " + why + "2499999999 ", 0), 0u) << plane.err;
    // At the limit it is decoded, and fails where its data ends.
    const Outcome raised = run(MIPWARP_RECTIFY, path("bomb.png") + " " + path("out.png") + kCorners +
                                   " --max-pixels 2500000000", dir_);
    EXPECT_EQ(raised.code, 1);
    EXPECT_EQ(raised.err.find("decompression"), std::string::npos) << raised.err;
    EXPECT_EQ(listing(), (std::vector<std::string>{"bomb.png", "one.png"}));
}

} // namespace
} // namespace mipwarp_tools
