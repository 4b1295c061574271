#include "voxscene/io/zip_archive.h"

#include <zip.h>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/util/limits.h"

namespace voxscene {
namespace fs = std::filesystem;

namespace {

// Entries past 4 GiB are no anchors file and no catalog model.
constexpr zip_uint64_t kMaxEntryBytes = zip_uint64_t(1) << 32;
// Deflate expands at most about 1032:1.
constexpr zip_uint64_t kMaxDeflateRatio = 1032;

std::string libzipMessage(int code) {
  zip_error_t ze;
  zip_error_init_with_code(&ze, code);
  std::string msg = zip_error_strerror(&ze);
  zip_error_fini(&ze);
  return msg;
}

// Refuses a size the archive cannot hold before anything is allocated for it.
void checkEntrySize(const zip_stat_t& st, std::uintmax_t archive_bytes, const std::string& where) {
  if (st.size > kMaxEntryBytes) throw FormatError(where + ": entry too large");
  if (!(st.valid & ZIP_STAT_COMP_SIZE) || !(st.valid & ZIP_STAT_COMP_METHOD))
    throw FormatError(where + ": the zip directory gives no compressed size or method");
  if (st.comp_method != ZIP_CM_STORE && st.comp_method != ZIP_CM_DEFLATE)
    throw FormatError(where + ": compression method " + std::to_string(st.comp_method) +
                      " is not supported (entries must be stored or deflated)");
  const zip_uint64_t most =
      st.comp_method == ZIP_CM_STORE ? st.comp_size : st.comp_size * kMaxDeflateRatio + kMaxDeflateRatio;
  if (st.comp_size > archive_bytes || st.size > most)
    throw FormatError(where + ": corrupt zip: the directory claims " + std::to_string(st.size) + " bytes from " +
                      std::to_string(st.comp_size) + " compressed (" +
                      (st.comp_method == ZIP_CM_STORE ? "stored" : "deflated") + ") in a " +
                      std::to_string(archive_bytes) + "-byte file");
}

}  // namespace

struct ZipArchive::Impl {
  fs::path path;
  std::uintmax_t bytes = 0;
  zip_t* zip = nullptr;

  std::string readIndex(zip_uint64_t index, const std::string& where) const {
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat_index(zip, index, 0, &st) != 0 || !(st.valid & ZIP_STAT_SIZE))
      throw FormatError(where + ": cannot stat the zip entry: " + zip_strerror(zip));
    checkEntrySize(st, bytes, where);
    checkMemoryBudget(static_cast<double>(st.size), where + " (inflated)");
    zip_file_t* f = zip_fopen_index(zip, index, 0);
    if (!f) throw FormatError(where + ": cannot open the zip entry: " + zip_strerror(zip));
    std::string out(static_cast<std::size_t>(st.size), '\0');
    const zip_int64_t got = out.empty() ? 0 : zip_fread(f, out.data(), out.size());
    // libzip checks an entry's CRC-32 only when a read reaches its end: read once more.
    char past_end = 0;
    const zip_int64_t more = got < 0 ? 0 : zip_fread(f, &past_end, 1);
    zip_fclose(f);
    if (got < 0 || static_cast<zip_uint64_t>(got) != st.size) throw FormatError(where + ": short read (corrupt zip?)");
    if (more != 0) throw FormatError(where + ": CRC-32 mismatch or trailing data (corrupt zip entry)");
    return out;
  }
};

ZipArchive::ZipArchive(const fs::path& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  const std::string file = path.string();
  checkInputFile(path);
  std::error_code ec;
  impl_->bytes = fs::file_size(path, ec);
  if (ec) throw IoError(file + ": cannot read: " + ec.message());
  int err = 0;
  impl_->zip = zip_open(file.c_str(), ZIP_RDONLY, &err);
  if (!impl_->zip) {
    const bool content = err == ZIP_ER_NOZIP || err == ZIP_ER_INCONS || err == ZIP_ER_CRC;
    const std::string msg = file + ": not a readable zip archive: " + libzipMessage(err);
    if (content) throw FormatError(msg);
    throw IoError(msg);
  }
}

ZipArchive::~ZipArchive() {
  if (impl_ && impl_->zip) zip_discard(impl_->zip);
}

const fs::path& ZipArchive::path() const { return impl_->path; }

bool ZipArchive::contains(const std::string& entry) const { return zip_name_locate(impl_->zip, entry.c_str(), 0) >= 0; }

std::size_t ZipArchive::size() const {
  const zip_int64_t n = zip_get_num_entries(impl_->zip, 0);
  return n < 0 ? 0 : static_cast<std::size_t>(n);
}

std::string ZipArchive::name(std::size_t index) const {
  const char* raw = zip_get_name(impl_->zip, static_cast<zip_uint64_t>(index), 0);
  return raw ? std::string(raw) : std::string();
}

std::string ZipArchive::read(const std::string& entry) const {
  const std::string where = impl_->path.string() + ":" + entry;
  const zip_int64_t index = zip_name_locate(impl_->zip, entry.c_str(), 0);
  if (index < 0) throw FormatError(where + ": no such entry");
  return impl_->readIndex(static_cast<zip_uint64_t>(index), where);
}

std::string ZipArchive::read(std::size_t index) const {
  return impl_->readIndex(static_cast<zip_uint64_t>(index), impl_->path.string() + ":" + name(index));
}

}  // namespace voxscene
