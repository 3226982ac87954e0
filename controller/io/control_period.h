// The control period: the one definition the controller, the deploy loop and
// its replay, the ECU simulator, the CAN cycle counter and the studies read.
// In controller/io (the crane interface) because every crane is read and
// written once per period, and the CAN backend may include only this layer.
#pragma once

#include <cstdint>

namespace crane::controller {

// In whole microseconds: the pacer's and the deploy log's stamps count in it.
inline constexpr int64_t kControlPeriodUs = 10000;
// 100 Hz [s]; the division rounds to the double nearest 0.01, as the literal does.
inline constexpr double kControlPeriod = static_cast<double>(kControlPeriodUs) / 1e6;
static_assert(kControlPeriod == 0.01);

}  // namespace crane::controller
