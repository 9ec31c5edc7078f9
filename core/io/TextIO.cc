// SPDX-License-Identifier: MIT
#include "core/io/TextIO.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <set>

namespace dpm {

void warnOnce(const std::string& key, const std::string& message) {
    static std::mutex m;
    static std::set<std::string> seen;
    std::lock_guard<std::mutex> lock(m);
    if (seen.insert(key).second) std::cerr << "warning: " << message << '\n';
}

std::string exact(double x) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, x);
    return std::string(buf, r.ptr);
}

std::string exact(const Vec3D& v) { return exact(v.X) + ' ' + exact(v.Y) + ' ' + exact(v.Z); }

std::vector<std::string> tokenize(std::string_view line) {
    std::vector<std::string> out;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        std::size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
        if (j > i) out.emplace_back(line.substr(i, j - i));
        i = j;
    }
    return out;
}

std::ifstream openInputFile(const std::string& path, std::string_view what) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) fail("cannot open {} '{}': {}", what, path, std::strerror(ENOENT));
    if (!std::filesystem::is_regular_file(path, ec)) fail("cannot read {} '{}': not a regular file", what, path);
    std::ifstream in(path);
    if (!in) fail("cannot open {} '{}': {}", what, path, std::strerror(errno));
    return in;
}

std::string readFileText(const std::string& path, std::string_view what, std::uintmax_t limit) {
    std::ifstream in = openInputFile(path, what);
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec) fail("cannot read {} '{}': {}", what, path, ec.message());
    if (size > limit) fail("{} '{}' has {} bytes; the limit is {} bytes", what, path, size, limit);
    std::string text(static_cast<std::size_t>(size), '\0');
    if (!in.read(text.data(), static_cast<std::streamsize>(size)))
        fail("cannot read {} '{}': {}", what, path, std::strerror(errno));
    return text;
}

bool LineReader::next(std::string& line) {
    // one character at a time from the stream's buffer, so that the bound holds before the memory is taken
    line.clear();
    std::streambuf* b = in_.rdbuf();
    int c = b->sbumpc();
    if (c == std::char_traits<char>::eof()) return false;
    ++line_;
    for (; c != std::char_traits<char>::eof() && c != '\n'; c = b->sbumpc()) {
        if (line.size() == limit_) fail("{}: the line is longer than the limit of {} bytes", where(), limit_);
        line.push_back(static_cast<char>(c));
    }
    return true;
}

std::string LineReader::where() const { return fmt::format("{} line {}", what_, line_); }

std::string printable(std::string_view s, std::size_t shown) {
    std::string out;
    for (std::size_t i = 0; i < s.size() && i < shown; ++i) {
        const auto c = static_cast<unsigned char>(s[i]);
        if (c < 0x20 || c == 0x7f) out += fmt::format("\\x{:02x}", c);
        else out += static_cast<char>(c);
    }
    if (s.size() > shown) out += "...";
    return out;
}

double parseDouble(std::string_view s, std::string_view what) {
    // strictly a decimal number, the whole text (correctly rounded by from_chars): an optional sign, digits, a
    // fraction and an exponent, or inf / nan. No hexadecimal (strtod would read "0x10" as 16), no blanks, no trailing
    // text; out of the range of a double is an error, not an infinity.
    const std::string_view digits = !s.empty() && s.front() == '+' ? s.substr(1) : s;
    double v = 0;
    const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    const bool twoSigns = !digits.empty() && digits.front() == '-' && s.front() == '+';
    if (digits.empty() || twoSigns || r.ec != std::errc() || r.ptr != digits.data() + digits.size())
        fail("cannot read '{}' as a number for {}", printable(s), what);
    return v;
}

long long parseInt(std::string_view s, std::string_view what) {
    long long v = 0;
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size())
        fail("cannot read '{}' as an integer for {}", printable(s), what);
    return v;
}

std::uint64_t parseUnsigned(std::string_view s, std::string_view what) {
    std::uint64_t v = 0;
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size())
        fail("cannot read '{}' as an unsigned integer for {}", printable(s), what);
    return v;
}

void requireFiniteValue(double v, std::string_view where, std::string_view field) {
    if (!std::isfinite(v)) fail("{}: {} {} is not a finite number", where, field, v);
}

double parseFinite(std::string_view s, std::string_view where, std::string_view field) {
    const double v = parseDouble(s, fmt::format("{} of {}", field, where));
    requireFiniteValue(v, where, field);
    return v;
}

long long parseIntInRange(std::string_view s, std::string_view where, std::string_view field, long long lo,
                          long long hi) {
    long long v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size())
        fail("{}: {} '{}' is not a whole number; allowed: [{}, {}]", where, field, printable(s), lo, hi);
    if (v < lo || v > hi) fail("{}: {} {} is out of range; allowed: [{}, {}]", where, field, v, lo, hi);
    return v;
}

double KeyValueLine::checked(double v, std::string_view key) const {
    if (finiteOnly_) requireFiniteValue(v, context_, key);
    return v;
}

int KeyValueLine::find(std::string_view key) const {
    for (std::size_t i = 0; i < t_.size(); ++i)
        if (t_[i] == key) return static_cast<int>(i);
    return -1;
}

const std::string& KeyValueLine::after(std::string_view key, int n) const {
    const int i = find(key);
    if (i < 0) fail("{}: keyword '{}' missing", context_, printable(key));
    if (i + 1 + n >= static_cast<int>(t_.size())) fail("{}: keyword '{}' lacks its value", context_, key);
    return t_[i + 1 + n];
}

} // namespace dpm
