// Outputs are written to a temporary name beside the destination and renamed into
// place, so an interrupted run never leaves a half-written file and never destroys
// what was there before.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace voxscene {

// Temporary path in the same directory (same filesystem, so rename is atomic).
std::filesystem::path temporaryPathFor(const std::filesystem::path& dest);

// Calls `write(tmp)` then renames tmp -> dest; removes tmp if `write` throws.
void writeAtomically(const std::filesystem::path& dest,
                     const std::function<void(const std::filesystem::path& tmp)>& write);

// Folders: replaces `dest` by the staged folder `staged` (beside it, made with
// temporaryPathFor); the old `dest` is removed only once the new one is in place.
void replaceFolder(const std::filesystem::path& staged, const std::filesystem::path& dest);

// Removes what an interrupted run left in `dir`: the temporaries temporaryPathFor made
// for `dir / name`, for each of `names` (nothing else is touched). Returns how many.
std::size_t removeStaleTemporaries(const std::filesystem::path& dir, const std::vector<std::string>& names);

// A whole folder, atomically: `write(staged)` fills a fresh folder beside `dest` (its
// parents are created), which then replaces `dest` (replaceFolder); the staged folder is
// removed if `write` throws, and `dest` is then as it was.
void writeFolderAtomically(const std::filesystem::path& dest,
                           const std::function<void(const std::filesystem::path& staged)>& write);

// Convenience: writes bytes atomically.
void writeFileAtomic(const std::filesystem::path& dest, const std::string& bytes);

// Checks an output folder before a long job starts rather than after it, creating
// nothing: the nearest existing folder on the way to `dir` (itself, if it exists) must
// be a folder where a probe file can be written and removed. Throws IoError
// "<what> <dir>: <reason>" (a file in the way, no permission, read-only disk).
void prepareOutputFolder(const std::filesystem::path& dir, const std::string& what);
// The same for an output file: its folder is prepared, and `file` must not be a folder.
void prepareOutputFile(const std::filesystem::path& file, const std::string& what);

// Reads a whole file; throws IoError naming it.
std::string readFileBytes(const std::filesystem::path& path);

}  // namespace voxscene
