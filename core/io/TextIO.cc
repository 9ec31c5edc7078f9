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

double parseDouble(std::string_view s, std::string_view what) {
    // strictly a decimal number, the whole text (correctly rounded by from_chars): an optional sign, digits, a
    // fraction and an exponent, or inf / nan. No hexadecimal (strtod would read "0x10" as 16), no blanks, no trailing
    // text; out of the range of a double is an error, not an infinity.
    const std::string_view digits = !s.empty() && s.front() == '+' ? s.substr(1) : s;
    double v = 0;
    const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    const bool twoSigns = !digits.empty() && digits.front() == '-' && s.front() == '+';
    if (digits.empty() || twoSigns || r.ec != std::errc() || r.ptr != digits.data() + digits.size())
        fail("cannot read '{}' as a number for {}", s, what);
    return v;
}

long long parseInt(std::string_view s, std::string_view what) {
    long long v = 0;
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size()) fail("cannot read '{}' as an integer for {}", s, what);
    return v;
}

std::uint64_t parseUnsigned(std::string_view s, std::string_view what) {
    std::uint64_t v = 0;
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size())
        fail("cannot read '{}' as an unsigned integer for {}", s, what);
    return v;
}

double KeyValueLine::checked(double v, std::string_view key) const {
    if (finiteOnly_ && !std::isfinite(v)) fail("{}: {} {} is not a finite number", context_, key, v);
    return v;
}

int KeyValueLine::find(std::string_view key) const {
    for (std::size_t i = 0; i < t_.size(); ++i)
        if (t_[i] == key) return static_cast<int>(i);
    return -1;
}

const std::string& KeyValueLine::after(std::string_view key, int n) const {
    const int i = find(key);
    if (i < 0) fail("{}: keyword '{}' missing", context_, key);
    if (i + 1 + n >= static_cast<int>(t_.size())) fail("{}: keyword '{}' lacks its value", context_, key);
    return t_[i + 1 + n];
}

} // namespace dpm
