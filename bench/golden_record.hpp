// The golden record (bench/golden/hashes.txt): the hash of every case of
// mipwarp_golden's corpus on every recorded path, kept small by writing each
// case's hash once, on its reference path, and another path's only where it
// differs. The file, line by line ('#' starts a comment):
//   paths <path> <path> ...                    the paths recorded
//   <group>: <leaf>=<hash> ...                 cases <group>/<leaf> on every recorded path...
//   <path>[,<path>...] <group>: <leaf>=<hash>  ...but where these paths give another hash
// A case is a name with at least one '/', its group what comes before the last.
#ifndef MIPWARP_BENCH_GOLDEN_RECORD_HPP
#define MIPWARP_BENCH_GOLDEN_RECORD_HPP

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace mipwarp_golden {

class GoldenRecord {
public:
    //! The record in `file`, or an empty one where there is no such file;
    //! throws std::runtime_error on a line it cannot read.
    static GoldenRecord read(const std::string& file);

    //! The paths recorded, in the file's order, then those recorded since.
    const std::vector<std::string>& paths() const { return paths_; }
    bool records(const std::string& path) const;
    //! The hash of case `name` on recorded path `path`; "" where the case is not in the record.
    std::string hash(const std::string& path, const std::string& name) const;

    //! Records path's hashes (case -> hash), replacing what it had.
    void record(const std::string& path, std::map<std::string, std::string> hashes);

    //! Writes the record: the cases in order, each with the recorded paths
    //! that compute it, its reference path first (whose hash is the base).
    void write(const std::string& file,
               const std::vector<std::pair<std::string, std::vector<std::string>>>& cases) const;

private:
    std::vector<std::string> paths_;
    std::map<std::string, std::string> base_;                             //!< case -> hash
    std::map<std::string, std::map<std::string, std::string>> differing_; //!< path -> case -> hash
};

} // namespace mipwarp_golden

#endif
