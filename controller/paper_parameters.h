// Table 7's controller parameters, the main cylinder's area ratio and the
// nominal payload, in one place for the controller, the measurements, the
// training and the studies.
#pragma once

#include <array>

namespace crane::controller {

// Table 7, per cylinder (main, knuckle, telescope).
inline constexpr std::array<double, 3> kPositionGain{15.0, 20.0, 2.0};           // k_p [1/m]
inline constexpr std::array<double, 3> kFeedforwardOut{30.16, 26.51, 3.33};      // k_ff+ [s/m]
inline constexpr std::array<double, 3> kFeedforwardIn{18.37, 14.72, 3.7};        // k_ff- [s/m]
inline constexpr double kGravity = 9.81;  // [m/s^2], the controller's (the MJCF's is the plant's)
inline constexpr double kPressureGain = 0.02;                                    // k_pL [1/bar]

// The laboratory crane's payload (section 7), the one the estimator is trained
// for (data/estimator_581kg.json) and every run, campaign and study defaults to [kg].
inline constexpr double kNominalPayloadKg = 581.0;

// Bore and rod diameters [m] of main and knuckle as the controller assumes them: standard pairs
// that give Table 7's area ratios and velocities (docs/model.md, "Sizes from Table 7").
inline constexpr double kMainBore = 0.160, kMainRod = 0.100;
inline constexpr double kKnuckleBore = 0.150, kKnuckleRod = 0.100;

// A_b / A_a of the main cylinder for eq. 52.
inline constexpr double kMainAreaRatio = 1.0 - (kMainRod * kMainRod) / (kMainBore * kMainBore);

}  // namespace crane::controller
