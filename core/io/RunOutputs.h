// SPDX-License-Identifier: MIT
#pragma once
/// \file RunOutputs.h
/// The files one run (one process) has made final, so that its outputs exist together or not at all: a run that
/// fails after some of its files were final (a disk filling up as the last record is written) removes them all.
/// Files register themselves when they get their final name (File, writeFileAtomically); the drivers call
/// removeAll() when a run fails.
///
/// Fault injection for the tests: with DPM_FAIL_OUTPUT=<text> in the environment, every write to an output whose
/// final name contains <text> fails as a full disk does (ENOSPC).
#include <string>
#include <vector>

namespace dpm::runOutputs {

/// `path` is final now, and belongs to this run.
void add(const std::string& path);
/// The final files of this run, in the order they were made final.
const std::vector<std::string>& list();
/// Removes every file of this run (a failed run) and forgets them.
void removeAll();
/// True when DPM_FAIL_OUTPUT names `path` (the write is then to fail with ENOSPC).
bool injectedFault(const std::string& path);

} // namespace dpm::runOutputs
