#include "accel/embree_device.h"

#include "core/error.h"

namespace obscura {

EmbreeDevice::EmbreeDevice(unsigned threads, const std::string& isa) {
  std::string config = threads > 0 ? "threads=" + std::to_string(threads) : "";
  if (!isa.empty()) config += (config.empty() ? "max_isa=" : ",max_isa=") + isa;
  device_ = rtcNewDevice(config.c_str());
  if (!device_) throw SystemError("cannot create the Embree device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
  rtcSetDeviceErrorFunction(device_, &EmbreeDevice::on_error, this);
}

EmbreeDevice::~EmbreeDevice() { rtcReleaseDevice(device_); }

void EmbreeDevice::on_error(void* self, RTCError code, const char* message) {
  auto* device = static_cast<EmbreeDevice*>(self);
  std::lock_guard<std::mutex> lock(device->mutex_);
  if (device->first_error_.empty())
    device->first_error_ = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (message ? message : "");
}

void EmbreeDevice::check(const std::string& what) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (first_error_.empty()) return;
  std::string error;
  std::swap(error, first_error_);
  throw SystemError(what + ": " + error);
}

}  // namespace obscura
