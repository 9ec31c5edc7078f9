// SPDX-License-Identifier: MIT
#include "core/io/BedFile.h"

#include "core/Error.h"
#include "core/io/File.h"
#include "core/io/TextIO.h"

#include <fstream>

namespace dpm {

namespace {
/// A thousand times the scene's bed: a longer file is not a bed (and is not read into memory whole).
constexpr std::size_t maxBedParticles = std::size_t(1) << 24;
} // namespace

std::vector<BedParticle> readBedFile(const std::string& path) {
    std::ifstream in = openInputFile(path, "bed file");
    LineReader lines(in, fmt::format("bed file '{}'", path));
    std::vector<BedParticle> bed;
    std::string line;
    while (lines.next(line)) {
        const auto hash = line.find('#');
        if (hash != std::string::npos) line.resize(hash);
        const auto t = tokenize(line);
        if (t.empty()) continue;
        const std::string where = lines.where();
        if (t.size() != 4) fail("{}: expected 'x y z r', found {} values", where, t.size());
        BedParticle p{{parseFinite(t[0], where, "x"), parseFinite(t[1], where, "y"), parseFinite(t[2], where, "z")},
                      parseFinite(t[3], where, "r")};
        if (!(p.radius > 0)) fail("{}: radius {} m must be > 0", where, p.radius);
        if (bed.size() == maxBedParticles) fail("{}: more than {} particles", where, maxBedParticles);
        bed.push_back(p);
    }
    if (bed.empty()) fail("bed file '{}' holds no particles", path);
    return bed;
}

void writeBedFile(const std::string& path, const std::vector<BedParticle>& bed, const std::string& comment) {
    std::string s;
    if (!comment.empty()) s += "# " + comment + "\n";
    s += "# columns: x y z r [m]\n";
    for (const auto& p : bed) s += exact(p.position) + ' ' + exact(p.radius) + '\n';
    writeFileAtomically(path, s);
}

} // namespace dpm
