// SPDX-License-Identifier: MIT
#include "core/io/BedFile.h"

#include "core/Error.h"
#include "core/io/File.h"
#include "core/io/TextIO.h"

#include <cerrno>
#include <cstring>
#include <fstream>

namespace dpm {

std::vector<BedParticle> readBedFile(const std::string& path) {
    std::ifstream in = openInputFile(path, "bed file");
    std::vector<BedParticle> bed;
    std::string line;
    std::size_t lineNo = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        const auto hash = line.find('#');
        if (hash != std::string::npos) line.resize(hash);
        const auto t = tokenize(line);
        if (t.empty()) continue;
        if (t.size() != 4) fail("bed file '{}' line {}: expected 'x y z r', found {} values", path, lineNo, t.size());
        const std::string where = fmt::format("bed file '{}' line {}", path, lineNo);
        BedParticle p{{parseDouble(t[0], where), parseDouble(t[1], where), parseDouble(t[2], where)},
                      parseDouble(t[3], where)};
        if (!(p.radius > 0)) fail("{}: radius {} m must be > 0", where, p.radius);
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
