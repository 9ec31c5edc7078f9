// SPDX-License-Identifier: MIT
#include "core/io/RunOutputs.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace dpm::runOutputs {

namespace {
struct Output {
    std::string path;
    bool replaced = false; ///< it took the place of a file of the same name
    std::string part;      ///< a continued stream: the "<name>.part" it was made final from
};
struct Outputs {
    std::vector<Output> files;
    bool continuing = false;
};
Outputs& outputs() {
    static Outputs o;
    return o;
}
/// The entry of `path`, made at its first registration: whether it replaced a file is that time's (a file this run
/// writes again replaces its own).
Output& entry(const std::string& path, bool replaced) {
    auto& f = outputs().files;
    const auto it = std::find_if(f.begin(), f.end(), [&](const Output& o) { return o.path == path; });
    return it != f.end() ? *it : f.emplace_back(Output{path, replaced, {}});
}
} // namespace

void add(const std::string& path, bool replaced) { entry(path, replaced); }

void addContinued(const std::string& path, const std::string& part) { entry(path, false).part = part; }

void markContinuing() { outputs().continuing = true; }

std::vector<std::string> list() {
    std::vector<std::string> paths;
    for (const Output& o : outputs().files) paths.push_back(o.path);
    return paths;
}

void removeAll() {
    std::error_code ec;
    for (const Output& o : outputs().files) {
        if (!o.part.empty()) std::filesystem::rename(o.path, o.part, ec);
        else if (!(outputs().continuing && o.replaced)) std::filesystem::remove(o.path, ec);
    }
    outputs().files.clear();
}

bool injectedFault(const std::string& path) {
    const char* text = std::getenv("DPM_FAIL_OUTPUT");
    return text && *text && path.find(text) != std::string::npos;
}

} // namespace dpm::runOutputs
