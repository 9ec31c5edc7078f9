// SPDX-License-Identifier: MIT
#pragma once
/// \file ResumedOptions.h
/// The options of a run that --resume continues (fill, release, prepare). A fresh run writes its effective options
/// beside its first checkpoint, as <out>/<program>.ini.part (the .ini layout, which --config reads); writeRunRecord
/// replaces it by <program>.ini when the run's records are written. A resumed run reads them back (from the .part,
/// or from the .ini of a run that ended unsettled and is continued), so that it runs on, and records, what the
/// interrupted run was started with. An option given again with another value is refused, unless a resume may change
/// it (the threads, which change no bit, and the time limit, which a resume is for).
#include "DriverCommon.h"

#include <string>

namespace dpm::driver {

/// The options a resume may give anew: the threads change no bit, and the time limit is what a resume is for. Not
/// given again, they keep the interrupted run's values too.
inline constexpr const char* resumeMayChange[] = {"threads", "t-max"};

/// A fresh run: <out>/<program>.ini.part holds `given` (call once the output folder is made and locked).
void writeRunOptions(const std::string& out, const std::string& program, const po::variables_map& given);

/// A resumed run: the interrupted run's options replace `given`'s (and the variables they are bound to), but for
/// those of resumeMayChange given again; another value of any other option given again is refused with one line.
/// --out, --resume and --config are this command line's.
void resumeRunOptions(const std::string& out, const std::string& program, po::options_description& opts,
                      po::variables_map& given);

} // namespace dpm::driver
