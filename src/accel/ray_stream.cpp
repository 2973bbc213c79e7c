#include "accel/ray_stream.h"

namespace obscura {

void OcclusionStream::open_packet(Open& open) {
  if (packet_count_ == packets_.size()) {
    RTCRay16& r = packets_.emplace_back();
    // The fields every ray shares, set once per packet's life (Embree changes only tfar);
    // push() writes the rest.
    for (uint32_t i = 0; i < kWidth; ++i) {
      r.tnear[i] = 0.0f;
      r.time[i] = 0.0f;
      r.mask[i] = 0xFFFFFFFFu;
      r.flags[i] = 0;
    }
    fill_.push_back(0);
  }
  fill_[packet_count_] = kWidth;  // until close_packets() says otherwise
  open = Open{packet_count_++, 0};
}

void OcclusionStream::close_packets() {
  for (Open& open : open_) {
    if (open.fill < kWidth) fill_[open.packet] = open.fill;
    open = Open{};
  }
}

}  // namespace obscura
