#include "voxscene/error.h"

namespace voxscene {

void checkFailed(const char* file, int line, const std::string& what) {
  throw std::logic_error(std::string("internal check failed at ") + file + ":" +
                         std::to_string(line) + ": " + what);
}

}  // namespace voxscene
