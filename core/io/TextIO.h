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
#include <istream>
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

/// The whole of a regular file of at most `limit` bytes (the limit named in the error: a file larger than any this
/// code writes is not read into memory).
std::string readFileText(const std::string& path, std::string_view what, std::uintmax_t limit);

/// The longest line a reader takes [bytes]. The lines of this code's and MercuryDPM's files are a few hundred bytes
/// (a table of many columns a few kilobytes); a longer one is damage or not a text file at all, and without a bound
/// one line of a file without line breaks would be read whole into memory.
constexpr std::size_t maxLineLength = std::size_t(1) << 16;

/// A text input line by line, each line at most `limit` bytes, counting the lines for the errors.
class LineReader {
public:
    /// `what`: the input as the errors name it, e.g. "bed file 'bed.txt'".
    LineReader(std::istream& in, std::string what, std::size_t limit = maxLineLength)
        : in_(in), what_(std::move(what)), limit_(limit) {}
    /// The next line without its line break; false at the end of the input. A longer line is a dpm::Error.
    bool next(std::string& line);
    std::size_t lineNumber() const { return line_; }
    /// "<what> line <n>", the place of the line read last.
    std::string where() const;

private:
    std::istream& in_;
    std::string what_;
    std::size_t limit_, line_ = 0;
};

/// Text from a file as an error message quotes it: control characters as \xNN (a line break in a message would
/// split the one-line error) and at most `shown` characters (the rest as "...").
std::string printable(std::string_view s, std::size_t shown = 40);

/// Split a line on blanks.
std::vector<std::string> tokenize(std::string_view line);

double parseDouble(std::string_view s, std::string_view what);
long long parseInt(std::string_view s, std::string_view what);
std::uint64_t parseUnsigned(std::string_view s, std::string_view what);

/// A physical quantity must be finite: "<where>: <field> nan is not a finite number".
void requireFiniteValue(double v, std::string_view where, std::string_view field);
/// parseDouble of a physical quantity, refusing NaN and inf.
double parseFinite(std::string_view s, std::string_view where, std::string_view field);
/// An index or a count: a whole number in [lo, hi], else an error naming the field, the value and the range.
long long parseIntInRange(std::string_view s, std::string_view where, std::string_view field, long long lo,
                          long long hi);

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
    /// The n-th value after `key` as a whole number in [lo, hi] (an index, a count).
    long long getIntInRange(std::string_view key, long long lo, long long hi, int n = 0) const {
        return parseIntInRange(after(key, n), context_, key, lo, hi);
    }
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
