#include "voxscene/io/safe_name.h"

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"

namespace voxscene {

// A safe name with a suffix of up to 16 bytes (".json", render's "_<id>.png" stem aside),
// as a temporary (11 bytes more), is still a file name.
static_assert(kMaxSafeNameBytes + kTemporaryNameExtra + 16 <= 255, "safe names too long for their temporaries");

bool isSafeName(const std::string& name) {
  // Leading '.': the names of temporaries (and hidden files); the length leaves room for
  // a temporary's extra bytes within a file name's 255.
  if (name.empty() || name.size() > kMaxSafeNameBytes || name[0] == '.') return false;
  for (unsigned char c : name)
    if (c < 0x20 || c == 0x7f || c == '/' || c == '\\') return false;
  return true;
}

void requireSafeName(const std::string& name, const std::string& where) {
  if (isSafeName(name)) return;
  std::string shown;
  for (unsigned char c : name.substr(0, 80)) {
    if (c < 0x20 || c == 0x7f) {
      static const char* hex = "0123456789abcdef";
      shown += std::string("\\x") + hex[c >> 4] + hex[c & 15];
    } else {
      shown += static_cast<char>(c);
    }
  }
  throw FormatError(where + ": '" + shown +
                    "' cannot be used as a file name (one path component: no '/', '\\' or control characters, not "
                    "starting with '.', at most " + std::to_string(kMaxSafeNameBytes) + " bytes)");
}

}  // namespace voxscene
