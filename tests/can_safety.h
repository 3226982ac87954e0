// The CAN layer's checks as a deployment with the default deploy configuration has them
// (runtime::CanSafety of a scenario without a deploy block): what a test's CanCrane runs with.
#pragma once

#include "backends/can/can_crane.h"
#include "runtime/deploy.h"
#include "scenario/scenario.h"

namespace crane::test {

inline can::SafetyConfig DefaultCanSafety() { return runtime::CanSafety(scenario::DeploySafety{}); }

inline can::CanCraneOptions DefaultCanOptions() {
  can::CanCraneOptions o;
  o.safety = DefaultCanSafety();
  return o;
}

}  // namespace crane::test
