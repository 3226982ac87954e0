// The MuJoCo crane: loading the MJCF with clear errors, and a binding from the
// controller's coordinates (cylinder positions) to the model's joints.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <stdexcept>
#include <string>

#include "controller/kinematics/kinematics.h"

namespace crane::sim {

// Bad input (missing or malformed MJCF, a model without the crane's parts):
// the CLI turns it into exit code 2.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ModelDeleter { void operator()(mjModel* m) const { mj_deleteModel(m); } };
struct DataDeleter { void operator()(mjData* d) const { mj_deleteData(d); } };
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// The shipped crane (mjcf/crane.xml in the source tree).
std::string DefaultModelPath();

// Compiles an MJCF file; throws ModelError with the file name and MuJoCo's message.
ModelPtr LoadModel(const std::string& path);

DataPtr MakeData(const mjModel* m);

// A joint equality as MuJoCo reads it, q1 - q1_0 = sum_i c_i (q2 - q2_0)^i
// with _0 the values in qpos0: q1 and dq1/dq2 for a value of q2.
struct Follower {
  double q1;
  double slope;
};
Follower EvalFollower(const mjModel* m, int equality, double q2);

// Names and indices of the crane's parts in a compiled model, and the pose
// assembly that puts every linkage body where the cylinder lengths say.
class Crane {
 public:
  // Throws ModelError naming the first missing joint, body, site or actuator.
  Crane(const mjModel* m, const kinematics::CraneGeometry& g = kinematics::DefaultGeometry());

  const kinematics::CraneGeometry& geometry() const { return geometry_; }

  // How the linkage bodies (rocker, coupler, cylinder) are placed: as the
  // model's follower equalities say (consistent with the dynamics), or by the
  // exact assembly of controller/kinematics (to check the MJCF's geometry).
  enum class Linkages { kModel, kExact };

  // Sets qpos for the cylinder positions (sensor coordinates), flexible joint
  // at `flex` [rad], rope hanging plumb; zero velocities; actuator targets at
  // the pose. Throws ModelError if a linkage cannot close.
  void SetPose(const mjModel* m, mjData* d, const kinematics::CylinderPositions& x, double flex = 0.0,
               Linkages linkages = Linkages::kModel) const;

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
  // Actuators: main, knuckle, tele1..tele4.
  const std::array<int, 6>& actuators() const { return actuators_; }
  // Joint equalities that make the linkage bodies follow the booms.
  const std::array<int, 8>& followers() const { return followers_; }

 private:
  struct LinkageJoints { int boom, rocker, coupler, barrel, rod; };
  struct LinkageReference { double rocker, coupler, barrel; };

  void SetLinkage(const mjModel* m, mjData* d, const kinematics::LinkageLayout& layout,
                  const LinkageJoints& j, const LinkageReference& ref, double pin_length,
                  double sensor_position, Linkages linkages) const;

  kinematics::CraneGeometry geometry_;
  LinkageJoints main_{}, knuckle_{};
  LinkageReference main_ref_{}, knuckle_ref_{};
  std::array<int, 4> tele_{};
  int flex_dof_, swing_dof_, flex_qpos_, swing_qpos_, tip_site_, payload_body_;
  std::array<int, 6> actuators_{};
  std::array<int, 8> followers_{};
  std::array<std::array<int, 3>, 2> pin_sites_{};
  double nominal_payload_;
  std::array<double, 3> nominal_inertia_{};
};

}  // namespace crane::sim
