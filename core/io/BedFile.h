// SPDX-License-Identifier: MIT
#pragma once
/// \file BedFile.h
/// Plain "x y z r" particle files (metres; '#' starts a comment), such as data/bed-12568.txt.
#include "core/Vec3D.h"

#include <string>
#include <vector>

namespace dpm {

struct BedParticle {
    Vec3D position;
    double radius;
};

/// Reads a bed file; a dpm::Error names the file and line of any malformed entry.
std::vector<BedParticle> readBedFile(const std::string& path);
/// Writes one (atomically).
void writeBedFile(const std::string& path, const std::vector<BedParticle>& bed, const std::string& comment);

} // namespace dpm
