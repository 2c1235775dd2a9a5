// The golden record's file (golden_record.hpp): read, looked up, written.
#include "golden_record.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mipwarp_golden {

namespace {

std::vector<std::string> split(const std::string& text, char by) {
    std::vector<std::string> parts;
    std::istringstream in(text);
    for (std::string part; std::getline(in, part, by);) parts.push_back(part);
    return parts;
}

std::string groupOf(const std::string& name) { return name.substr(0, name.rfind('/')); }
std::string leafOf(const std::string& name) { return name.substr(name.rfind('/') + 1); }

} // namespace

GoldenRecord GoldenRecord::read(const std::string& file) {
    GoldenRecord r;
    std::ifstream in(file);
    int number = 0;
    for (std::string line; std::getline(in, line);) {
        ++number;
        if (line.empty() || line[0] == '#') continue;
        std::istringstream fields(line);
        std::string first;
        fields >> first;
        const auto bad = [&](const char* what) {
            return std::runtime_error(file + ":" + std::to_string(number) + ": " + what);
        };
        if (first == "paths") {
            for (std::string p; fields >> p;) r.paths_.push_back(p);
            continue;
        }
        // "<group>:" or "<paths> <group>:", then the cases.
        std::vector<std::string> differs;
        std::string group = first;
        if (group.back() != ':') {
            differs = split(first, ',');
            for (const std::string& p : differs)
                if (!r.records(p)) throw bad("a path that the paths line does not name");
            fields >> group;
        }
        if (group.size() < 2 || group.back() != ':') throw bad("no '<group>:'");
        group.pop_back();
        for (std::string entry; fields >> entry;) {
            const size_t eq = entry.find('=');
            if (eq == std::string::npos) throw bad("an entry that is not <leaf>=<hash>");
            const std::string name = group + "/" + entry.substr(0, eq), hash = entry.substr(eq + 1);
            if (differs.empty()) r.base_[name] = hash;
            for (const std::string& p : differs) r.differing_[p][name] = hash;
        }
    }
    return r;
}

bool GoldenRecord::records(const std::string& path) const {
    return std::find(paths_.begin(), paths_.end(), path) != paths_.end();
}

std::string GoldenRecord::hash(const std::string& path, const std::string& name) const {
    if (!records(path)) return "";
    const auto p = differing_.find(path);
    if (p != differing_.end()) {
        const auto it = p->second.find(name);
        if (it != p->second.end()) return it->second;
    }
    const auto it = base_.find(name);
    return it == base_.end() ? "" : it->second;
}

void GoldenRecord::record(const std::string& path, std::map<std::string, std::string> hashes) {
    if (!records(path)) paths_.push_back(path);
    differing_[path] = std::move(hashes);
}

void GoldenRecord::write(const std::string& file,
                         const std::vector<std::pair<std::string, std::vector<std::string>>>& cases) const {
    std::ofstream out(file);
    out << "# mipwarp_golden's record (bench/golden_record.hpp): each case's hash on its reference path,\n"
           "# then other paths' hashes where they differ. Re-record on a machine that runs every build:\n"
           "#   build/bench/mipwarp_golden --write bench/golden/hashes.txt\n";
    out << "paths";
    for (const std::string& p : paths_) out << " " << p;
    out << "\n";
    // One line per group, in the order of its first case, each followed by
    // the lines of the paths that differ on some of its cases.
    std::vector<std::pair<std::string, std::vector<size_t>>> groups; // group, its cases
    std::map<std::string, size_t> groupIndex;
    for (size_t i = 0; i < cases.size(); ++i) {
        const std::string group = groupOf(cases[i].first);
        const auto it = groupIndex.emplace(group, groups.size()).first;
        if (it->second == groups.size()) groups.emplace_back(group, std::vector<size_t>());
        groups[it->second].second.push_back(i);
    }
    for (const auto& g : groups) {
        std::string base = g.first + ":";
        std::vector<std::pair<std::string, std::string>> differences; // "<paths>", its entries
        for (const size_t i : g.second) {
            const std::string& name = cases[i].first;
            const std::vector<std::string>& on = cases[i].second;
            if (on.empty()) continue;
            const std::string reference = hash(on[0], name);
            base += " " + leafOf(name) + "=" + reference;
            // The other paths by the hash they give, where it is not the reference's.
            std::vector<std::pair<std::string, std::string>> byHash; // hash, "<paths>"
            for (size_t k = 1; k < on.size(); ++k) {
                const std::string h = hash(on[k], name);
                if (h == reference) continue;
                const auto same = std::find_if(byHash.begin(), byHash.end(), [&](const auto& e) { return e.first == h; });
                if (same == byHash.end()) byHash.emplace_back(h, on[k]);
                else same->second += "," + on[k];
            }
            for (const auto& e : byHash) {
                const std::string entry = " " + leafOf(name) + "=" + e.first;
                const auto line = std::find_if(differences.begin(), differences.end(),
                                               [&](const auto& d) { return d.first == e.second; });
                if (line == differences.end()) differences.emplace_back(e.second, entry);
                else line->second += entry;
            }
        }
        out << base << "\n";
        for (const auto& d : differences) out << d.first << " " << g.first << ":" << d.second << "\n";
    }
}

} // namespace mipwarp_golden
