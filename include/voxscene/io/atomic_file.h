// Outputs are written to a temporary name beside the destination and renamed into
// place, so an interrupted run never leaves a half-written file and never destroys
// what was there before.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace voxscene {

// Temporary path in the same directory (same filesystem, so rename is atomic).
std::filesystem::path temporaryPathFor(const std::filesystem::path& dest);

// Calls `write(tmp)` then renames tmp -> dest; removes tmp if `write` throws.
void writeAtomically(const std::filesystem::path& dest,
                     const std::function<void(const std::filesystem::path& tmp)>& write);

// Folders: replaces `dest` by the staged folder `staged` (beside it, made with
// temporaryPathFor); the old `dest` is removed only once the new one is in place.
void replaceFolder(const std::filesystem::path& staged, const std::filesystem::path& dest);

// Convenience: writes bytes atomically.
void writeFileAtomic(const std::filesystem::path& dest, const std::string& bytes);

// Reads a whole file; throws IoError naming it.
std::string readFileBytes(const std::filesystem::path& path);

}  // namespace voxscene
