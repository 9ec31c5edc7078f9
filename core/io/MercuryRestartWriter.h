// SPDX-License-Identifier: MIT
#pragma once
/// \file MercuryRestartWriter.h
/// The state of a simulation in MercuryDPM's "MercuryDPM 1.0" restart layout (the key-value lines of its samples in
/// tests/data/mercurydpm/), so that a MercuryDPM driver can start from one of our beds. What maps to what, and what
/// such a driver must still supply (the movable wall's mass and friction, ...): docs/file-formats.md, "MercuryDPM's
/// restart layout, written". Written from the public API, as the other writers in core/io/.
#include <string>

namespace dpm {

class DPMBase;
struct Vec3D;

/// MercuryDPM's orientation of an InfiniteWall with outward unit normal n: the unit quaternion (q0, q1, q2, q3) that
/// turns the x axis onto n (half-angle form: (1 + n.x, 0, -n.z, n.y), normalised; the turn by pi about y for
/// n = -x, where that form vanishes).
void wallOrientationFromNormal(const Vec3D& n, double q[4]);
/// The inverse: the image of the x axis under the unit quaternion q (an InfiniteWall's normal).
Vec3D normalFromWallOrientation(const double q[4]);

/// The text of the restart file. `s` must hold its contacts: after a force pass, or after readRestartFile and
/// initialiseSolve (which carries the restart's contacts into the lists). Refuses (dpm::Error) what the layout cannot
/// hold as MercuryDPM reads it: damping scaled with the reduced mass, rolling friction.
std::string makeMercuryRestartText(const DPMBase& s);

/// Reads our restart `in` (first line `dpm-impact-restart 1`) and writes it to `out` in MercuryDPM's layout,
/// atomically (a temporary, then renamed). Refuses an `out` that is `in`.
void exportMercuryRestart(const std::string& in, const std::string& out);

} // namespace dpm
