#include "util/embree_device.h"

#include "voxscene/error.h"

namespace voxscene {

RTCDevice embreeDevice() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice("threads=1");
    if (!d) throw Error("Embree: cannot create a device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
    return d;
  }();
  return device;
}

}  // namespace voxscene
