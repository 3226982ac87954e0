// The scenario file the scenario, sweep and batch tests start from: the lab
// path's start, a 12 s run with one impulse, the dynamic compensator alone and
// two model overrides (one plugin attribute, one field of the compiled model).
#pragma once

namespace crane::test {

inline constexpr const char* kGood =
    "name: test\n"
    "payload: 581\n"
    "duration: 12\n"
    "path:\n"
    "  from: [0.395, 0.6151, 3.288]\n"
    "impulses:\n"
    "  - {time: 2, duration: 0.1, force: 4000}\n"
    "controller:\n"
    "  position_control: false\n"
    "  dynamic_compensation: true\n"
    "model_overrides:\n"
    "  bulk_modulus: 1.5e9\n"
    "  flex_damping: 2.5e4\n";

}  // namespace crane::test
