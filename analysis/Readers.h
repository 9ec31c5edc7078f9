// SPDX-License-Identifier: MIT
#pragma once
/// \file Readers.h
/// Readers of the output files, ours and MercuryDPM's: .data (xballs format 14), .fstat, .ene, .restart, and the
/// reductions the study needs (F_base per frame from a .fstat).
#include "core/Vec3D.h"

#include <limits>
#include <map>
#include <string>
#include <vector>

namespace dpm::analysis {

/// One particle line of a .data frame.
struct DataParticle {
    Vec3D position, velocity, angularVelocity;
    double radius = 0, info = 0;
};
struct DataFrame {
    double time = 0;
    Vec3D min, max;
    std::vector<DataParticle> particles;
    int dimensions = 3; ///< 3: `N time xmin ymin zmin xmax ymax zmax`, 14 columns; 2: `N time xmin ymin xmax ymax`, 8
};
/// All frames of a .data file: 3-D (14 columns per particle `x y z vx vy vz r ax ay az wx wy wz info`) or MercuryDPM's
/// 2-D (8 columns `x y vx vy r angle omega info`; z, vz, wx, wy are 0 and omega is wz). Every frame of a file has the
/// dimensions of its first.
std::vector<DataFrame> readDataFile(const std::string& path);

/// One contact line of a .fstat frame.
struct FstatContact {
    double time = 0;
    int i = 0, j = 0;          ///< j < 0: wall index -1-j
    Vec3D contactPoint;
    double overlap = 0, tangentialOverlap = 0, normalForce = 0, tangentialForce = 0;
    Vec3D normal, tangent;
    bool isWall() const { return j < 0; }
    int wallIndex() const { return -1 - j; }
};
struct FstatFrame {
    double time = 0;
    Vec3D min, max;
    double rMin = 0, rMax = 0; ///< NaN where MercuryDPM wrote `nan nan` (a system without particles)
    /// The frame header's marker: `# time 1` (our files and MercuryDPM's default): cx cy cz are the contact point;
    /// `# time 0`: they are the contact's centre point instead.
    bool centrePoint = false;
    std::vector<FstatContact> contacts;
};
std::vector<FstatFrame> readFstatFile(const std::string& path);

/// Sum of the signed normal force of the contacts with wall `wallIndex` in a frame (Eq. 6 for the base) [N].
double wallNormalForce(const FstatFrame& f, int wallIndex, bool compressiveOnly = false);

/// A whitespace table with a header line of column names (.ene files, our per-step logs).
struct Table {
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;
    /// Index of a column, or a dpm::Error naming the missing column and the file.
    std::size_t column(const std::string& name) const;
    std::vector<double> get(const std::string& name) const;
    std::string source;
    bool oldHeader = false; ///< readEneFile mapped MercuryDPM's older names (`t`, `ene_gra`, ...)
};
/// Columns of a table in which NaN is a value: "not yet" (the impact log's projectile columns before the projectile is
/// placed) and "none" (the centre of mass MercuryDPM writes into a .ene for a system without particles). Everywhere
/// else a table holds physical quantities, which must be finite.
bool mayBeNaN(const std::string& column);
/// Reads a .ene file (ours or MercuryDPM's; old headers "t ene_gra ene_kin ..." or "time ene_gra ..." are mapped to
/// the current names, `t` to `time`). NaN is a value in the centre of mass columns only (MercuryDPM's empty system).
Table readEneFile(const std::string& path);
/// How readTable splits a line: on blanks (our logs, .ene), or on commas or semicolons when the line has one, else on
/// blanks, with quotes around names removed (CSV from a spreadsheet or a sweep).
enum class TableSyntax { Blanks, CsvOrBlanks };
/// Reads any table whose first non-comment line names the columns ('#' comments allowed before it); a first line of
/// numbers only (a headerless table) is refused.
Table readTable(const std::string& path, TableSyntax syntax = TableSyntax::Blanks);

/// A particle line of a restart: the .data fields (info = indSpecies) and the inverse mass.
struct RestartParticle : DataParticle {
    /// 1/mass [1/kg]: MercuryDPM's `invMass` (0: a fixed particle), or 1/`mass` of ours (0 when `fixed 1`); NaN on a
    /// line with neither (the older layouts' invMass is read too)
    double invMass = std::numeric_limits<double>::quiet_NaN();
};
/// A wall line of a key-value restart (ours or "MercuryDPM 1.0").
struct RestartWall {
    std::string type;
    unsigned species = 0;
    Vec3D position, velocity;
    /// The outward unit normal: our `normal`, or the image of the x axis under MercuryDPM's `orientation` quaternion
    /// (an InfiniteWall's normal; for other MercuryDPM types just that axis); hasNormal false on a line with neither.
    Vec3D normal;
    bool hasNormal = false;
};
/// An interaction line of a key-value restart: its partners and tangential spring.
struct RestartContact {
    std::string type;
    unsigned p = 0, i = 0; ///< particle ids, or (wall) the particle's id and the wall's index
    bool wall = false;     ///< `particleWallIds` rather than `particleIds`
    Vec3D slidingSpring;   ///< zero on a line without `slidingSpring` (a frictionless interaction)
};
/// Particles, walls, contacts and time of a .restart file, ours or MercuryDPM's ("MercuryDPM 1.0" key-value layout,
/// or the older `restart_version 2` and `3` layouts with positional `BP` particle lines). Lines are counted per
/// section (`Walls N`, `Particles N`, ...): every wall is listed whatever its type; a particle of any type is read
/// from its common fields (position, velocity, radius); one whose fields cannot be read is counted in
/// unreadParticleTypes. Walls and contacts in detail (walls, contacts) from the key-value layouts only.
struct RestartSummary {
    std::string format;  ///< "dpm-impact" or "MercuryDPM"
    std::string version; ///< the first line's version ("1", "1.0") or "restart_version 3"
    std::string name;
    double time = 0, timeStep = 0;
    std::vector<RestartParticle> particles;
    std::vector<std::string> wallTypes;
    std::vector<RestartWall> walls;
    std::vector<RestartContact> contacts;
    std::map<std::string, std::size_t> particleTypes, unreadParticleTypes, boundaryTypes, interactionTypes;
    std::size_t interactions = 0;
};
RestartSummary readRestartSummary(const std::string& path);

/// A flat JSON object such as the drivers' summary.json: numbers, strings and booleans by key.
struct JsonObject {
    std::map<std::string, std::string> values; ///< raw text (strings unquoted)
    double number(const std::string& key) const;
    const std::string& text(const std::string& key) const;
    bool has(const std::string& key) const { return values.count(key) > 0; }
    std::string source;
};
JsonObject readJson(const std::string& path);

} // namespace dpm::analysis
