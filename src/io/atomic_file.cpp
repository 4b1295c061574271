#include "voxscene/io/atomic_file.h"

#include <fstream>
#include <random>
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
    fs::remove(tmp, ec);
    throw IoError("cannot rename into " + dest.string() + ": " + ec.message());
  }
}

void writeFileAtomic(const fs::path& dest, const std::string& bytes) {
  writeAtomically(dest, [&](const fs::path& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw IoError("cannot write " + tmp.string());
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.close();
    if (!f) throw IoError("write failed: " + tmp.string());
  });
}

std::string readFileBytes(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError("cannot read " + path.string());
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace voxscene
