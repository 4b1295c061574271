#include "voxscene/util/failpoint.h"

#include <csignal>
#include <cstdlib>
#include <cstring>

namespace voxscene {

void failpoint(const char* name) {
  static const char* armed = std::getenv("VOXSCENE_FAILPOINT");
  if (armed && std::strcmp(armed, name) == 0) std::raise(SIGKILL);
}

}  // namespace voxscene
