#include "voxscene/io/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "voxscene/error.h"
#include "voxscene/util/limits.h"

namespace voxscene {
namespace fs = std::filesystem;

fs::path temporaryPathFor(const fs::path& dest) {
  static thread_local std::mt19937_64 rng(std::random_device{}() ^ static_cast<unsigned>(getpid()));
  std::ostringstream name;
  name << "." << dest.filename().string() << ".tmp" << std::hex << (rng() & 0xffffffu);
  return dest.parent_path() / name.str();
}

void replaceFolder(const fs::path& staged, const fs::path& dest) {
  std::error_code ec;
  fs::path old;
  if (fs::exists(dest)) {
    old = temporaryPathFor(dest);
    fs::rename(dest, old, ec);
    if (ec) throw IoError("cannot move aside " + dest.string() + ": " + ec.message());
  }
  fs::rename(staged, dest, ec);
  if (ec) {
    if (!old.empty()) fs::rename(old, dest);
    throw IoError("cannot rename " + staged.string() + " to " + dest.string() + ": " + ec.message());
  }
  if (!old.empty()) fs::remove_all(old, ec);
}

bool isTemporaryName(const std::string& f) {
  const auto dot = f.rfind(".tmp");
  if (f.size() < 2 || f[0] != '.' || dot == std::string::npos || dot == 0) return false;
  const std::string hex = f.substr(dot + 4);
  return !hex.empty() && hex.find_first_not_of("0123456789abcdef") == std::string::npos;
}

std::size_t removeStaleTemporaries(const fs::path& dir, const std::vector<std::string>& names) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  std::set<std::string> prefixes;
  for (const auto& n : names) prefixes.insert("." + n + ".tmp");
  std::size_t removed = 0;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (!isTemporaryName(f) || !prefixes.count(f.substr(0, f.rfind(".tmp") + 4))) continue;
    fs::remove_all(e.path(), ec);
    if (!ec) ++removed;
  }
  return removed;
}

namespace {

[[noreturn]] void writeFailed(const fs::path& dest, int err) {
  throw IoError("cannot write " + dest.string() + ": " + std::strerror(err ? err : EIO));
}

// fsync of a file or folder; `dest` names it in the error. Folders on filesystems that
// cannot sync them (EINVAL) are accepted.
void syncPath(const fs::path& p, const fs::path& dest, bool folder) {
  const int fd = ::open(p.c_str(), (folder ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) writeFailed(dest, errno);
  int err = 0;
  if (::fsync(fd) != 0 && !(folder && (errno == EINVAL || errno == EROFS))) err = errno;
  if (::close(fd) != 0 && !err) err = errno;
  if (err) writeFailed(dest, err);
}

}  // namespace

void writeBytesToFile(const fs::path& file, std::string_view bytes, const fs::path& dest) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) writeFailed(dest, errno);
  int err = 0;
  for (std::size_t done = 0; done < bytes.size() && !err;) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) err = n < 0 ? errno : EIO;
    else done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && !err) err = errno;
  if (err) writeFailed(dest, err);
}

void writeAtomically(const fs::path& dest, const std::function<void(const fs::path&)>& write) {
  const fs::path parent = dest.has_parent_path() ? dest.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw IoError("cannot create directory " + parent.string() + ": " + ec.message());
  const fs::path tmp = temporaryPathFor(dest);
  try {
    write(tmp);
    syncPath(tmp, dest, false);  // what the write left in the page cache, on disk (or its error)
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, dest, ec);
  if (ec) {
    const std::string why = ec.message();  // before remove() overwrites ec
    fs::remove(tmp, ec);
    throw IoError("cannot write " + dest.string() + ": " + why);
  }
  syncPath(parent, dest, true);  // the rename itself
}

void writeFolderAtomically(const fs::path& dest, const std::function<void(const fs::path&)>& write) {
  std::error_code ec;
  const fs::path parent = dest.has_parent_path() ? dest.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (ec) throw IoError("cannot create directory " + parent.string() + ": " + ec.message());
  const fs::path staged = temporaryPathFor(dest);
  try {
    fs::create_directories(staged);
    write(staged);
    syncPath(staged, dest, true);
    replaceFolder(staged, dest);
  } catch (const IoError& e) {
    // Named by where the file was to go, not by the staged folder that is now gone.
    fs::remove_all(staged, ec);
    std::string what = e.what();
    for (std::size_t at; (at = what.find(staged.string())) != std::string::npos;)
      what.replace(at, staged.string().size(), dest.string());
    throw IoError(what);
  } catch (...) {
    fs::remove_all(staged, ec);
    throw;
  }
  syncPath(parent, dest, true);
}

void writeFileAtomic(const fs::path& dest, const std::string& bytes) {
  writeAtomically(dest, [&](const fs::path& tmp) { writeBytesToFile(tmp, bytes, dest); });
}

void prepareOutputFolder(const fs::path& dir, const std::string& what) {
  const std::string where = what + " " + dir.string();
  std::error_code ec;
  // Nothing is created here (a refused run leaves nothing behind): the nearest existing
  // folder on the way must be a folder one can write in.
  fs::path p = dir.empty() ? fs::path(".") : dir;
  while (!fs::exists(p, ec)) {
    const fs::path up = p.has_parent_path() ? p.parent_path() : fs::path(".");
    if (up == p) break;
    p = up;
  }
  if (!fs::is_directory(p, ec))
    throw IoError(where + ": " + (p == dir ? std::string("is a file, not a folder") : p.string() + " is a file, not a folder"));
  const fs::path probe = temporaryPathFor(p / ".write-probe");
  {
    errno = 0;
    std::ofstream f(probe, std::ios::binary);
    if (!f) throw IoError(where + ": cannot write in " + p.string() + ": " + std::strerror(errno ? errno : EACCES));
  }
  fs::remove(probe, ec);
}

void prepareOutputFile(const fs::path& file, const std::string& what) {
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw IoError(what + " " + file.string() + ": is a folder, expected a file name");
  prepareOutputFolder(file.has_parent_path() ? file.parent_path() : fs::path("."), what);
}

void checkInputFile(const fs::path& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw IoError("cannot read " + path.string() + ": " + std::strerror(ENOENT));
  if (fs::is_directory(st)) throw IoError(path.string() + ": is a folder, expected a file");
  if (!fs::is_regular_file(st))
    throw IoError(path.string() + ": is not a regular file (a pipe, socket or device): give a file");
  checkInputSize(static_cast<double>(fs::file_size(path, ec)), path.string());
}

std::string readFileBytes(const fs::path& path) {
  checkInputFile(path);
  errno = 0;
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError("cannot read " + path.string() + ": " + std::strerror(errno ? errno : ENOENT));
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace voxscene
