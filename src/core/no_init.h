// Storage for a value that is always written before it is read. Our small vector types zero
// themselves on construction; an array of them in a hot loop then costs a memset per call (seen
// in profiles of the obscurance estimator), which this wrapper avoids.
#pragma once

namespace obscura {

template <typename T>
union NoInit {
  T value;
  NoInit() {}  // deliberately leaves `value` unconstructed; T must be trivially copyable
};

}  // namespace obscura
