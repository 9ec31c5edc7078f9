// SPDX-License-Identifier: MIT
#pragma once
/// \file File.h
/// An output file of the simulation (MercuryDPM: File), with its type and save count. Output is buffered and written
/// under a temporary name: a stream (ONE_FILE) is written to "<name>.part" and renamed when the run finishes; a
/// numbered or overwritten file (MULTIPLE_FILES, restart) is written to "<name>.tmp" and renamed when complete. A run
/// that fails or is killed therefore never leaves a half-written file under a final name. Every write, flush and close
/// is checked; a file with its final name is recorded as the run's (RunOutputs.h), so that a failing run removes it.
#include <cstdint>
#include <cstdio>
#include <string>

namespace dpm {

enum class FileType { NO_FILE, ONE_FILE, MULTIPLE_FILES, MULTIPLE_FILES_PADDED };

const char* toString(FileType t);
FileType fileTypeFromString(const std::string& s);

class File {
public:
    File() = default;
    File(const File&) = delete;
    File& operator=(const File&) = delete;
    ~File() { abort(); }

    void setFileType(FileType t) { type_ = t; }
    FileType getFileType() const { return type_; }
    void setSaveCount(unsigned n) { saveCount_ = n == 0 ? 1 : n; }
    unsigned getSaveCount() const { return saveCount_; }
    unsigned getCounter() const { return counter_; }
    void setCounter(unsigned c) { counter_ = c; }
    std::uint64_t getLastSavedTimeStep() const { return lastSaved_; }
    void setLastSavedTimeStep(std::uint64_t s) { lastSaved_ = s; }
    /// Due at this step (every saveCount steps, from step 0).
    bool isDue(std::uint64_t step) const {
        return type_ != FileType::NO_FILE && step % saveCount_ == 0 && !(written_ && lastSaved_ == step);
    }

    /// Final name of the file (or, for numbered files, of frame `counter`).
    std::string finalName() const;
    void setBaseName(const std::string& base) { base_ = base; }

    /// Appends text to the current frame; for ONE_FILE streams it goes to "<name>.part".
    void write(const char* data, std::size_t n);
    void write(const std::string& s) { write(s.data(), s.size()); }
    /// Ends the frame written at `step`: numbered files are closed and renamed, streams are flushed when their buffer
    /// is full.
    void endFrame(std::uint64_t step);
    /// Closes and renames everything (end of a run).
    void commit();
    /// Removes temporary files (a failed run); a stream continued from a checkpoint keeps its "<name>.part", so that
    /// the checkpoint can be resumed again (RunOutputs.h).
    void abort();
    bool isOpen() const { return fp_ != nullptr; }
    /// Writes the buffer out and returns the size of the stream on disk (recorded in checkpoints) [bytes].
    std::uint64_t flushForCheckpoint();
    /// Continues the stream "<name>.part" of an interrupted run: truncates it to the size the checkpoint recorded
    /// (dropping what was written after it) and appends from there. A missing or shorter file is an error.
    void resume(std::uint64_t bytes);
    /// Forget counters (a run that starts from another run's restart writes its own files from frame 0).
    void resetCounters() { counter_ = 0; lastSaved_ = 0; written_ = false; }
    /// After a resume: the frame of `step` is already in the file.
    void markWritten(std::uint64_t step) { written_ = true; lastSaved_ = step; }
    std::uint64_t getCheckpointBytes() const { return checkpointBytes_; }
    void setCheckpointBytes(std::uint64_t b) { checkpointBytes_ = b; }

private:
    void openIfNeeded();
    void flushBuffer();
    void closeAndRename();
    FileType type_ = FileType::ONE_FILE;
    unsigned saveCount_ = 20;
    unsigned counter_ = 0;
    std::uint64_t lastSaved_ = 0;
    bool written_ = false;
    bool continued_ = false; ///< resumed from a checkpoint (resume)
    std::string base_;   ///< e.g. "out/run.fstat"
    std::string tmp_;    ///< the temporary path currently open
    std::FILE* fp_ = nullptr;
    std::string buf_;
    std::uint64_t checkpointBytes_ = 0;
};

/// Writes `content` to `path` atomically (temporary name, then rename), every write checked; `path` is then one of
/// this run's outputs (RunOutputs.h).
void writeFileAtomically(const std::string& path, const std::string& content);

} // namespace dpm
