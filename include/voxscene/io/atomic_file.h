// Outputs are written to a temporary name beside the destination, synced and renamed
// into place, so an interrupted run or a full disk never leaves a half-written file and
// never destroys what was there before: every write, sync and close is checked, and a
// failure throws IoError naming the destination ("cannot write F: No space left on
// device") after removing what was staged.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace voxscene {

// Temporary path in the same directory (same filesystem, so rename is atomic):
// ".<name>.tmp<hex>", 11 bytes longer than the name. No safe name takes it
// (safe_name.h: no leading '.').
std::filesystem::path temporaryPathFor(const std::filesystem::path& dest);
inline constexpr std::size_t kTemporaryNameExtra = 11;
// Whether a file name is one temporaryPathFor makes.
bool isTemporaryName(const std::string& filename);

// Calls `write(tmp)`, syncs tmp, renames tmp -> dest and syncs the folder; removes tmp
// if any of it fails. `write` must throw where its library reports a failure; libraries
// that do not (OpenVDB's and OpenImageIO's file writers) write to memory, then
// writeFileAtomic.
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

// Writes bytes atomically (as writeAtomically).
void writeFileAtomic(const std::filesystem::path& dest, const std::string& bytes);
// Writes `bytes` to `file` with every write and the close checked (IoError naming
// `dest`); no sync, no rename: the piece writeAtomically's callers use.
void writeBytesToFile(const std::filesystem::path& file, std::string_view bytes, const std::filesystem::path& dest);

// Checks an output folder before a long job starts rather than after it, creating
// nothing: the nearest existing folder on the way to `dir` (itself, if it exists) must
// be a folder where a probe file can be written and removed. Throws IoError
// "<what> <dir>: <reason>" (a file in the way, no permission, read-only disk).
void prepareOutputFolder(const std::filesystem::path& dir, const std::string& what);
// The same for an output file: its folder is prepared, and `file` must not be a folder.
void prepareOutputFile(const std::filesystem::path& file, const std::string& what);

// Refuses (IoError / LimitError naming it) what is not a regular file (a FIFO would block
// forever, /dev/zero never end) or is over --max-input-mb.
void checkInputFile(const std::filesystem::path& path);
// Reads a whole file, checked by checkInputFile first; throws IoError naming it.
std::string readFileBytes(const std::filesystem::path& path);

}  // namespace voxscene
