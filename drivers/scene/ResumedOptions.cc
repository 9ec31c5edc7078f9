// SPDX-License-Identifier: MIT
#include "ResumedOptions.h"

#include "core/Error.h"
#include "core/io/File.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string_view>

namespace dpm::driver {

namespace {
bool mayChange(std::string_view key) {
    return std::find(std::begin(resumeMayChange), std::end(resumeMayChange), key) != std::end(resumeMayChange);
}
bool thisCommandLines(std::string_view key) { return key == "out" || key == "resume" || key == "config" || key == "help"; }
std::string partName(const std::string& out, const std::string& program) { return out + "/" + program + ".ini.part"; }
} // namespace

void writeRunOptions(const std::string& out, const std::string& program, const po::variables_map& given) {
    writeEffectiveOptions(partName(out, program), given, program);
}

void resumeRunOptions(const std::string& out, const std::string& program, po::options_description& opts,
                      po::variables_map& given) {
    std::error_code ec;
    const std::string checkpoint = out + "/" + program + ".restart";
    if (!std::filesystem::exists(checkpoint, ec)) fail("cannot open restart file '{}': nothing to resume", checkpoint);
    std::string path = partName(out, program);
    if (!std::filesystem::is_regular_file(path, ec)) path = out + "/" + program + ".ini"; // ended unsettled
    if (!std::filesystem::is_regular_file(path, ec))
        fail("cannot resume in '{}': neither {}.ini.part nor {}.ini (the interrupted run's options) is there", out,
             program, program);
    std::ifstream in(path);
    po::variables_map interrupted;
    try {
        po::store(po::parse_config_file(in, opts), interrupted);
    } catch (const po::error& e) {
        fail("cannot resume from '{}': {}", path, e.what());
    }
    for (auto it = interrupted.begin(); it != interrupted.end();) {
        const std::string& key = it->first;
        if (thisCommandLines(key) || (mayChange(key) && isGiven(given, key.c_str()))) {
            it = interrupted.erase(it);
            continue;
        }
        if (isGiven(given, key.c_str()) && optionText(given[key]) != optionText(it->second))
            fail("--resume: --{} {} differs from the interrupted run's {} (a resumed run keeps its checkpoint's)", key,
                 optionText(given[key]), optionText(it->second));
        ++it;
    }
    po::notify(interrupted); // the bound variables take the interrupted run's values
    for (const auto& [key, value] : interrupted) {
        // "given" keeps meaning given on this command line (isGiven), with the interrupted run's value
        const bool defaulted = !isGiven(given, key.c_str());
        given.erase(key);
        given.insert({key, po::variable_value(value.value(), defaulted)});
    }
}

} // namespace dpm::driver
