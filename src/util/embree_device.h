// The process's one Embree device (internal: Embree stays out of public headers).
// Devices are thread-safe; "threads=1" because callers parallelise themselves.
#pragma once

#include <embree3/rtcore.h>

namespace voxscene {

RTCDevice embreeDevice();

}  // namespace voxscene
