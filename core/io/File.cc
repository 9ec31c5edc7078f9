// SPDX-License-Identifier: MIT
#include "core/io/File.h"

#include "core/Error.h"
#include "core/io/RunOutputs.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>

namespace dpm {

const char* toString(FileType t) {
    switch (t) {
    case FileType::NO_FILE: return "NO_FILE";
    case FileType::ONE_FILE: return "ONE_FILE";
    case FileType::MULTIPLE_FILES: return "MULTIPLE_FILES";
    case FileType::MULTIPLE_FILES_PADDED: return "MULTIPLE_FILES_PADDED";
    }
    return "NO_FILE";
}

FileType fileTypeFromString(const std::string& s) {
    if (s == "NO_FILE") return FileType::NO_FILE;
    if (s == "ONE_FILE") return FileType::ONE_FILE;
    if (s == "MULTIPLE_FILES") return FileType::MULTIPLE_FILES;
    if (s == "MULTIPLE_FILES_PADDED") return FileType::MULTIPLE_FILES_PADDED;
    fail("unknown file type '{}' (NO_FILE, ONE_FILE, MULTIPLE_FILES, MULTIPLE_FILES_PADDED)", s);
}

std::string File::finalName() const {
    switch (type_) {
    case FileType::MULTIPLE_FILES: return fmt::format("{}.{}", base_, counter_);
    case FileType::MULTIPLE_FILES_PADDED: return fmt::format("{}.{:04}", base_, counter_);
    default: return base_;
    }
}

namespace {

// The messages name the final file, not its temporary.

/// The temporary beside `path` cannot be created: the trouble is its folder's (missing, not a folder, read-only), so
/// the message names the folder.
[[noreturn]] void createFailed(const std::string& path, int err) {
    const std::string dir = std::filesystem::path(path).parent_path().string();
    fail("cannot write output file {}: cannot create files in folder '{}': {}", path, dir.empty() ? "." : dir,
         std::strerror(err));
}

/// Gives `tmp` its final name `path` and records it as this run's (RunOutputs.h), `continued`: a stream continued
/// from a checkpoint (a failed run renames it back). The temporary is removed if the rename fails, unless continued.
void makeFinal(const std::string& tmp, const std::string& path, bool continued) {
    std::error_code ec;
    const bool replaced = std::filesystem::exists(path, ec);
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::error_code ignored;
        if (!continued) std::filesystem::remove(tmp, ignored);
        fail("cannot write output file {}: {}", path, ec.message());
    }
    if (continued) runOutputs::addContinued(path, tmp);
    else runOutputs::add(path, replaced);
}

[[noreturn]] void writeFailed(const std::string& path, int err) {
    fail("cannot write output file {}: {}", path, std::strerror(err));
}

/// errno of a failed write (a fault injected for the tests reads as a full disk).
int writeError(const std::string& path) { return runOutputs::injectedFault(path) ? ENOSPC : errno; }

} // namespace

void File::openIfNeeded() {
    if (fp_) return;
    const bool stream = type_ == FileType::ONE_FILE;
    tmp_ = finalName() + (stream ? ".part" : ".tmp");
    fp_ = std::fopen(tmp_.c_str(), "wb");
    if (!fp_) {
        const int err = errno;
        tmp_.clear(); // nothing to remove
        createFailed(finalName(), err);
    }
}

void File::closeAndRename() {
    std::FILE* fp = fp_;
    fp_ = nullptr; // closed below whatever happens: abort() must not close it again
    if (std::fclose(fp) != 0 || runOutputs::injectedFault(finalName()))
        writeFailed(finalName(), writeError(finalName()));
    makeFinal(tmp_, finalName(), continued_);
    tmp_.clear();
}

void File::flushBuffer() {
    if (buf_.empty()) return;
    openIfNeeded();
    if (std::fwrite(buf_.data(), 1, buf_.size(), fp_) != buf_.size() || runOutputs::injectedFault(finalName()))
        writeFailed(finalName(), writeError(finalName()));
    buf_.clear();
}

void File::write(const char* data, std::size_t n) {
    if (type_ == FileType::NO_FILE) return;
    buf_.append(data, n);
}

void File::endFrame(std::uint64_t step) {
    if (type_ == FileType::NO_FILE) return;
    written_ = true;
    lastSaved_ = step;
    if (type_ == FileType::ONE_FILE) {
        ++counter_;
        if (buf_.size() > (1u << 20)) flushBuffer();
        return;
    }
    // a numbered file is complete now: write it under its temporary name, then rename
    flushBuffer();
    openIfNeeded();
    closeAndRename();
    ++counter_;
}

std::uint64_t File::flushForCheckpoint() {
    if (type_ != FileType::ONE_FILE) return 0;
    flushBuffer();
    if (!fp_) return 0;
    const long size = std::fflush(fp_) == 0 ? std::ftell(fp_) : -1;
    if (size < 0) writeFailed(finalName(), errno);
    return checkpointBytes_ = static_cast<std::uint64_t>(size);
}

void File::resume(std::uint64_t bytes) {
    runOutputs::markContinuing();
    if (type_ != FileType::ONE_FILE) return;
    continued_ = true;
    tmp_ = finalName() + ".part";
    std::error_code ec;
    const auto size = std::filesystem::file_size(tmp_, ec);
    if (bytes == 0 && ec) {
        tmp_.clear(); // nothing had been written at the checkpoint
        return;
    }
    if (ec) fail("cannot resume output file {}: it is missing (the checkpoint expects {} bytes)", tmp_, bytes);
    if (size < bytes) fail("cannot resume output file {}: it has {} bytes, the checkpoint expects {}", tmp_, size, bytes);
    std::filesystem::resize_file(tmp_, bytes, ec);
    if (ec) fail("cannot resume output file {}: {}", tmp_, ec.message());
    fp_ = std::fopen(tmp_.c_str(), "ab");
    if (!fp_) fail("cannot resume output file {}: {}", tmp_, std::strerror(errno));
    written_ = counter_ > 0;
}

void File::commit() {
    if (type_ != FileType::ONE_FILE) return;
    if (!written_ && buf_.empty() && !fp_) return;
    flushBuffer();
    openIfNeeded();
    closeAndRename();
}

void File::abort() {
    buf_.clear();
    if (fp_) {
        std::fclose(fp_);
        fp_ = nullptr;
    }
    if (!tmp_.empty()) {
        std::error_code ec;
        if (!continued_) std::filesystem::remove(tmp_, ec); // a continued stream stays, as a kill leaves it
        tmp_.clear();
    }
}

void writeFileAtomically(const std::string& path, const std::string& content) {
    const std::string tmp = path + ".tmp";
    std::FILE* fp = std::fopen(tmp.c_str(), "wb");
    if (!fp) createFailed(path, errno);
    bool ok = std::fwrite(content.data(), 1, content.size(), fp) == content.size();
    ok = std::fclose(fp) == 0 && ok && !runOutputs::injectedFault(path);
    if (!ok) {
        const int err = writeError(path);
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        writeFailed(path, err);
    }
    makeFinal(tmp, path, false);
}

} // namespace dpm
