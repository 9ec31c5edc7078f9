// SPDX-License-Identifier: MIT
#pragma once
/// \file RunOutputs.h
/// The files one run (one process) has made final, so that its outputs exist together or not at all: a run that
/// fails after some of its files were final (a disk filling up as the last record is written) removes them all.
/// Files register themselves when they get their final name (File, writeFileAtomically); the drivers call
/// removeAll() when a run fails.
///
/// A run that continues an interrupted one from its checkpoint (--resume) and fails leaves the folder as a kill
/// would, resumable again once the trouble is mended: the streams it continued stay "<name>.part" (a stream it had
/// made final is renamed back), the files it rewrote (the checkpoint) stay, and only the files new to the folder are
/// removed. Removing the checkpoint and the streams instead would throw away the interrupted run's work as well.
///
/// Fault injection for the tests: with DPM_FAIL_OUTPUT=<text> in the environment, every write to an output whose
/// final name contains <text> fails as a full disk does (ENOSPC).
#include <string>
#include <vector>

namespace dpm::runOutputs {

/// `path` is final now, and belongs to this run; `replaced`: it took the place of a file of the same name.
void add(const std::string& path, bool replaced = false);
/// `path`, a stream this run continued from `part` (its "<name>.part"), is final now: a failed run renames it back.
void addContinued(const std::string& path, const std::string& part);
/// This run continues an interrupted one (a stream was resumed from its checkpoint).
void markContinuing();
/// The final files of this run, in the order they were made final.
std::vector<std::string> list();
/// Undoes every file of this run (a failed run) and forgets them: removes it, or, in a run that continues an
/// interrupted one, leaves a rewritten file and renames a continued stream back to its "<name>.part".
void removeAll();
/// True when DPM_FAIL_OUTPUT names `path` (the write is then to fail with ENOSPC).
bool injectedFault(const std::string& path);

} // namespace dpm::runOutputs
