// SPDX-License-Identifier: MIT
#pragma once
/// \file OutputFiles.h
/// MercuryDPM's per-frame output files, written from a const view of the simulation (its public getters): the .data
/// frame (xballs format 14) and the .fstat frame (contacts). Layouts in docs/file-formats.md.
#include "core/Interaction.h"
#include "core/io/File.h"

#include <fmt/format.h>

#include <vector>

namespace dpm {

class DPMBase;

/// One .data frame: "N time xmin ymin zmin xmax ymax zmax", then "x y z vx vy vz r alpha beta gamma wx wy wz info"
/// per particle in id order (info: DPMBase::getInfo).
void writeDataFrame(const DPMBase& s, File& f);

/// Writes .fstat frames: three comment lines, then "time i j cx cy cz delta deltat fn ft nx ny nz tx ty tz" per
/// contact; walls as j = -1 - wallIndex with the wall's own normal (from the grain into the wall); particle pairs
/// once from each side (as MercuryDPM lists them); deltat is minus the tangential spring's length, as MercuryDPM
/// writes it (-0 without a spring). The text is formatted in blocks on the run's threads and written
/// in block order: the same bytes for any number of threads.
class FstatWriter {
public:
    /// One frame; wallsOnly: the wall contacts only (the pairs left out).
    void write(const DPMBase& s, File& f, bool wallsOnly);

private:
    std::vector<Interaction> walls_;         ///< scratch: the frame's wall contacts
    std::vector<fmt::memory_buffer> text_;   ///< the text of each thread's block of contacts
};

} // namespace dpm
