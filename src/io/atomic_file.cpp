#include "voxscene/io/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <system_error>

#include <unistd.h>

#include "voxscene/error.h"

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

std::size_t removeStaleTemporaries(const fs::path& dir, const std::vector<std::string>& names) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  std::set<std::string> prefixes;
  for (const auto& n : names) prefixes.insert("." + n + ".tmp");
  std::size_t removed = 0;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    const auto dot = f.rfind(".tmp");
    if (f.empty() || f[0] != '.' || dot == std::string::npos) continue;
    const std::string hex = f.substr(dot + 4);
    if (hex.empty() || hex.find_first_not_of("0123456789abcdef") != std::string::npos) continue;
    if (!prefixes.count(f.substr(0, dot + 4))) continue;
    fs::remove_all(e.path(), ec);
    if (!ec) ++removed;
  }
  return removed;
}

void writeAtomically(const fs::path& dest, const std::function<void(const fs::path&)>& write) {
  if (dest.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(dest.parent_path(), ec);
    if (ec) throw IoError("cannot create directory " + dest.parent_path().string() + ": " + ec.message());
  }
  const fs::path tmp = temporaryPathFor(dest);
  try {
    write(tmp);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, dest, ec);
  if (ec) {
    const std::string why = ec.message();  // before remove() overwrites ec
    fs::remove(tmp, ec);
    throw IoError("cannot write " + dest.string() + ": " + why);
  }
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
    replaceFolder(staged, dest);
  } catch (...) {
    fs::remove_all(staged, ec);
    throw;
  }
}

void writeFileAtomic(const fs::path& dest, const std::string& bytes) {
  writeAtomically(dest, [&](const fs::path& tmp) {
    errno = 0;
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw IoError("cannot write " + dest.string() + ": " + std::strerror(errno ? errno : EIO));
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.close();
    if (!f) throw IoError("cannot write " + dest.string() + ": " + std::strerror(errno ? errno : EIO));
  });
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

std::string readFileBytes(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw IoError(path.string() + ": is a folder, expected a file");
  errno = 0;
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError("cannot read " + path.string() + ": " + std::strerror(errno ? errno : ENOENT));
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace voxscene
