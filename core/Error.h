// SPDX-License-Identifier: MIT
#pragma once
/// \file Error.h
/// Every user-facing failure is a dpm::Error with a one-line message that names the offending value and its limit.
/// Drivers catch it in main(), print "error: <message>" and exit with status 2.
#include <fmt/format.h>
#include <stdexcept>
#include <string>

namespace dpm {

class Error : public std::runtime_error {
public:
    explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// Throw a dpm::Error with a fmt-formatted one-line message.
template <class... Args>
[[noreturn]] void fail(fmt::format_string<Args...> f, Args&&... args) {
    throw Error(fmt::format(f, std::forward<Args>(args)...));
}

/// Print a warning once per distinct key (to stderr).
void warnOnce(const std::string& key, const std::string& message);

} // namespace dpm
