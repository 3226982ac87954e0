// The MuJoCo crane: loading the MJCF with clear errors, and a binding from the
// controller's coordinates (cylinder positions) to the model's joints.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "kinematics/kinematics.h"
#include "plugins/plant_linkage.h"
#include "core/errors.h"
#include "scenario/run_spec.h"

namespace crane::sim {

struct ModelDeleter { void operator()(mjModel* m) const { mj_deleteModel(m); } };
struct DataDeleter { void operator()(mjData* d) const { mj_deleteData(d); } };
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// The shipped crane (share/crane/mjcf/crane.xml beside the program, core/install_paths.h), hydraulic.
std::string DefaultModelPath();
// The same structure with built-in position servos (mjcf/crane_servo.xml).
std::string ServoModelPath();

// Compiles an MJCF file; throws InputError with the file name and MuJoCo's message.
ModelPtr LoadModel(const std::string& path);

// The same with plugin attributes overridden (scenario/run_spec.h), through
// mjSpec (sim/model_source.h); a study that compiles several plants of one file
// uses ModelCache instead (one parse, one compile per distinct plant).
using scenario::PluginOverrides;
ModelPtr LoadModel(const std::string& path, const PluginOverrides& overrides);

DataPtr MakeData(const mjModel* m);

// The plant's geometry as the MJCF gives it: Figure 7's lengths from the
// bodies (main_boom, knuckle_boom, telescope_carrier, tele1), the linkages from
// the custom numerics (plugins/plant_linkage.h), the strokes from the stage
// joints' ranges, x_t retracted from the tip site. Eq. 29's polynomials are the
// controller's approximation and stay zero here. Throws InputError.
kinematics::CraneGeometry PlantGeometry(const mjModel* m);

// Names and indices of the crane's parts in a compiled model, the pose
// assembly from cylinder positions, and the drawing of the linkages: all on
// the plant's own geometry, never the controller's nominal one.
class CraneModel {
 public:
  // Throws InputError naming the first missing joint, body, site, actuator or
  // numeric.
  explicit CraneModel(const mjModel* m);

  // The plant's geometry (PlantGeometry of the model).
  const kinematics::CraneGeometry& geometry() const { return geometry_; }

  // Sets qpos for the cylinder positions (sensor coordinates), flexible joint
  // at `flex` [rad], rope hanging plumb, stages extended one after the other
  // from stage 1 (the order the out-stroke gives); zero velocities, valves
  // neutral (servo targets at the pose for crane_servo.xml). Draws the
  // linkages and leaves the kinematics done. Throws InputError if a linkage
  // cannot close.
  void SetPose(const mjModel* m, mjData* d, const kinematics::CylinderPositions& x, double flex = 0.0) const;

  // The linkage bodies (rockers, couplers, cylinder barrels and rods) carry no
  // mass and no joints: they are mocap bodies, placed here by the exact
  // kinematics for the present boom angles. Runs mj_kinematics before (for
  // the booms) and after (for the drawn parts). For rendering and checks.
  void PoseLinkages(const mjModel* m, mjData* d) const;
  // Tip (laser-tracker reflector) in the xz-plane [m]; needs kinematics done.
  kinematics::TipPosition Tip(const mjData* d) const;

  // Largest distance between the rocker's, coupler's and rod's ends at the
  // pin R of either linkage [m]; needs kinematics done.
  double PinMismatch(const mjModel* m, const mjData* d) const;

  // Payload mass [kg]; 0 removes it (the hook and rope stay). Scales the
  // payload's inertia with its mass and refreshes the model's constants.
  void SetPayload(mjModel* m, mjData* d, double mass) const;
  double NominalPayload() const { return nominal_payload_; }

  int flex_dof() const { return flex_dof_; }
  int swing_dof() const { return swing_dof_; }
  int tip_site() const { return tip_site_; }
  int payload_body() const { return payload_body_; }
  // True when the hydraulic plugins drive the crane (mjcf/crane.xml), false
  // for the built-in servos (mjcf/crane_servo.xml).
  bool hydraulic() const { return hydraulic_; }
  // What the crane's transducers give for circuit i (0 main, 1 knuckle,
  // 2 telescope): position in sensor coordinates [m] (x_t for the
  // telescope) and both chamber pressures [Pa]. Needs sensors computed
  // (mj_forward or mj_step); hydraulic model only.
  struct CylinderReading {
    double position, p_a, p_b;
  };
  CylinderReading Reading(const mjModel* m, const mjData* d, int circuit) const;
  // Actuators: main, knuckle, tele1..tele4.
  const std::array<int, 6>& actuators() const { return actuators_; }

 private:
  // Mocap indices of one linkage's drawn parts, its boom's joint and body,
  // and the parts' angles in the MJCF's drawing (zero joint angle).
  struct LinkageParts {
    int boom_joint, boom_body, parent_body;  // parent: the body the linkage's base pins sit on
    int rocker, coupler, barrel, rod;        // mocap ids
    double rocker_ref, coupler_ref, barrel_ref, rod_ref;  // [rad], rod_ref [m] of sensor coordinate
  };
  LinkageParts MakeParts(const mjModel* m, const char* name, const kinematics::LinkageLayout& layout,
                         const kinematics::CylinderRange& range, const char* parent);
  void PoseLinkage(const mjModel* m, mjData* d, const kinematics::LinkageLayout& layout,
                   const kinematics::CylinderRange& range, const LinkageParts& parts) const;

  kinematics::CraneGeometry geometry_;
  LinkageParts main_{}, knuckle_{};
  std::array<int, 4> tele_{};
  int flex_dof_, swing_dof_, flex_qpos_, swing_qpos_, tip_site_, payload_body_;
  std::array<int, 6> actuators_{};
  std::array<int, 3> cylinder_sensors_{-1, -1, -1};
  std::array<std::array<int, 3>, 2> pin_sites_{};
  double nominal_payload_;
  bool hydraulic_ = false;
  std::array<double, 3> nominal_inertia_{};
};

}  // namespace crane::sim
