// SPDX-License-Identifier: MIT
#pragma once
/// \file Readers.h
/// Readers of the output files, ours and MercuryDPM's: .data (xballs format 14), .fstat, .ene, .restart, and the
/// reductions the study needs (F_base per frame from a .fstat).
#include "core/Vec3D.h"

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
};
/// All frames of a .data file (3-D format: 14 columns per particle).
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
    double rMin = 0, rMax = 0;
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
};
/// Reads a .ene file (ours or MercuryDPM's; old headers "time ene_gra ene_kin ..." are mapped to the current names).
Table readEneFile(const std::string& path);
/// How readTable splits a line: on blanks (our logs, .ene), or on commas or semicolons when the line has one, else on
/// blanks, with quotes around names removed (CSV from a spreadsheet or a sweep).
enum class TableSyntax { Blanks, CsvOrBlanks };
/// Reads any table whose first non-comment line names the columns ('#' comments allowed before it).
Table readTable(const std::string& path, TableSyntax syntax = TableSyntax::Blanks);

/// Particles, walls and time of a .restart file, ours or MercuryDPM's.
struct RestartSummary {
    std::string format; ///< "dpm-impact" or "MercuryDPM"
    std::string name;
    double time = 0, timeStep = 0;
    std::vector<DataParticle> particles;
    std::vector<std::string> wallTypes;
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
