// SPDX-License-Identifier: MIT
#pragma once
/// \file TextIO.h
/// Exact text round trip of doubles (shortest representation that reads back to the same bits) and a tokenised
/// "keyword value ..." line reader, shared by the restart writer/reader and the analysis readers.
#include "core/Error.h"
#include "core/Vec3D.h"

#include <charconv>
#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace dpm {

/// Shortest decimal text that parses back to exactly x.
std::string exact(double x);
std::string exact(const Vec3D& v);

/// Opens a text input for reading: a regular file only (a folder would read as empty, a device such as /dev/zero
/// forever), else a one-line error naming `what` and `path`.
std::ifstream openInputFile(const std::string& path, std::string_view what);

/// Split a line on blanks.
std::vector<std::string> tokenize(std::string_view line);

double parseDouble(std::string_view s, std::string_view what);
long long parseInt(std::string_view s, std::string_view what);
std::uint64_t parseUnsigned(std::string_view s, std::string_view what);

/// A "keyword value value keyword value ..." line, as in MercuryDPM's restart files.
class KeyValueLine {
public:
    explicit KeyValueLine(std::vector<std::string> tokens, std::string context)
        : t_(std::move(tokens)), context_(std::move(context)) {}
    const std::vector<std::string>& tokens() const { return t_; }
    bool has(std::string_view key) const { return find(key) >= 0; }
    /// The n-th token after `key` (0-based), or a dpm::Error naming the key and the line.
    const std::string& after(std::string_view key, int n = 0) const;
    /// From now on every number read must be finite (a restart file: NaN or inf there is damage, not state).
    void requireFinite() { finiteOnly_ = true; }
    double getDouble(std::string_view key) const { return checked(parseDouble(after(key), key), key); }
    double getDoubleOr(std::string_view key, double fallback) const {
        return has(key) ? getDouble(key) : fallback;
    }
    long long getInt(std::string_view key) const { return parseInt(after(key), key); }
    Vec3D getVec3D(std::string_view key) const {
        return {checked(parseDouble(after(key, 0), key), key), checked(parseDouble(after(key, 1), key), key),
                checked(parseDouble(after(key, 2), key), key)};
    }

private:
    int find(std::string_view key) const;
    double checked(double v, std::string_view key) const;
    bool finiteOnly_ = false;
    std::vector<std::string> t_;
    std::string context_;
};

} // namespace dpm
