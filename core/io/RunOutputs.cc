// SPDX-License-Identifier: MIT
#include "core/io/RunOutputs.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace dpm::runOutputs {

namespace {
std::vector<std::string>& files() {
    static std::vector<std::string> f;
    return f;
}
} // namespace

void add(const std::string& path) {
    auto& f = files();
    if (std::find(f.begin(), f.end(), path) == f.end()) f.push_back(path);
}

const std::vector<std::string>& list() { return files(); }

void removeAll() {
    std::error_code ec;
    for (const std::string& p : files()) std::filesystem::remove(p, ec);
    files().clear();
}

bool injectedFault(const std::string& path) {
    const char* text = std::getenv("DPM_FAIL_OUTPUT");
    return text && *text && path.find(text) != std::string::npos;
}

} // namespace dpm::runOutputs
