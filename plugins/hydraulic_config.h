// MJCF attributes shared by the hydraulic plugins: fluid, supply, directional
// valve and counterbalance valve. Units are SI (Pa, m^3/s). Every one is
// required (a missing one is an error naming the instance and the attribute):
// the plant's numbers are the MJCF's alone (docs/model.md), none in C++.
#pragma once

#include <vector>

#include "hydraulics/fluid.h"
#include "hydraulics/valve.h"
#include "plugins/attributes.h"

namespace crane::plugins {

// Names of the shared attributes, for a plugin's registration list.
std::vector<const char*> SharedHydraulicAttributes();

hydraulics::Fluid ReadFluid(const Attributes& a);
hydraulics::LoadSensingSupply ReadSupply(const Attributes& a);
hydraulics::DirectionalValveParams ReadValve(const Attributes& a);
hydraulics::CounterbalanceParams ReadCounterbalance(const Attributes& a);
int ReadSubsteps(const Attributes& a);

}  // namespace crane::plugins
