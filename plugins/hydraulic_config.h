// MJCF attributes shared by the hydraulic plugins: fluid, supply, directional
// valve and counterbalance valve. Units are SI (Pa, m^3/s); the defaults are
// the documented choices of docs/model.md.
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
hydraulics::DirectionalValveParams ReadValve(const Attributes& a, double default_return_dp);
hydraulics::CounterbalanceParams ReadCounterbalance(const Attributes& a);
int ReadSubsteps(const Attributes& a);

}  // namespace crane::plugins
