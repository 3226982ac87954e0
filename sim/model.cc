#include "sim/model.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "core/install_paths.h"
#include "plugins/hydraulic_plugins.h"
#include "sim/model_source.h"

namespace crane::sim {
namespace {

double Direction(const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); }

int Require(const mjModel* m, mjtObj type, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) {
    throw InputError(fmt::format("the model has no {} named '{}' (is it the crane MJCF?)",
                                 mju_type2Str(type), name));
  }
  return id;
}

}  // namespace

std::string DefaultModelPath() { return core::SharePath("mjcf/crane.xml"); }
std::string ServoModelPath() { return core::SharePath("mjcf/crane_servo.xml"); }

// Both through mjSpec (sim/model_source.h): the overrides are typed numerics on
// a copy of the parsed file, not edits of its text.
ModelPtr LoadModel(const std::string& path) { return ModelSource(path).Compile({}); }

ModelPtr LoadModel(const std::string& path, const PluginOverrides& overrides) {
  return ModelSource(path).Compile(overrides);
}

DataPtr MakeData(const mjModel* m) {
  mjData* d = mj_makeData(m);
  if (!d) throw InputError("mj_makeData failed (out of memory?)");
  return DataPtr(d);
}

kinematics::CraneGeometry PlantGeometry(const mjModel* m) {
  kinematics::CraneGeometry g{};
  Require(m, mjOBJ_BODY, "column");  // the main linkage's parent
  // Figure 7: the bodies sit at (-l1, l2), (l3, l4) and (l5, -l6) of their
  // parents, unrotated at zero joint angles.
  auto pos = [&](const char* body) {
    const int b = Require(m, mjOBJ_BODY, body);
    const mjtNum* q = m->body_quat + 4 * b;
    if (q[0] != 1.0 || q[1] != 0.0 || q[2] != 0.0 || q[3] != 0.0) {
      throw InputError(fmt::format("body '{}' must not be rotated in its parent (Figure 7's frames)", body));
    }
    return Eigen::Vector2d(m->body_pos[3 * b], m->body_pos[3 * b + 2]);
  };
  const Eigen::Vector2d mb = pos("main_boom"), kb = pos("knuckle_boom"), tb = pos("telescope_carrier") + pos("tele1");
  g.dh = {-mb.x(), mb.y(), kb.x(), kb.y(), tb.x(), -tb.y()};
  const auto main = plugins::ReadPlantLinkage(m, "main"), knuckle = plugins::ReadPlantLinkage(m, "knuckle");
  g.main = main.layout;
  g.main_range = main.range;
  g.knuckle = knuckle.layout;
  g.knuckle_range = knuckle.range;
  // The strokes and x_t retracted as the telescope plugin reads them (plugins/plant_linkage.h).
  for (int i = 0; i < 4; ++i) {
    g.telescope_strokes[i] = plugins::StageStroke(m, Require(m, mjOBJ_JOINT, fmt::format("tele{}", i + 1).c_str()));
  }
  g.telescope_retracted = plugins::TelescopeZero(m, Require(m, mjOBJ_BODY, "tele1"), "tip");
  return g;
}

CraneModel::CraneModel(const mjModel* m) : geometry_(PlantGeometry(m)) {
  const auto& g = geometry_;
  auto joint = [&](const char* n) { return Require(m, mjOBJ_JOINT, n); };
  main_ = MakeParts(m, "main", g.main, g.main_range, "column");
  knuckle_ = MakeParts(m, "knuckle", g.knuckle, g.knuckle_range, "main_boom");
  tele_ = {joint("tele1"), joint("tele2"), joint("tele3"), joint("tele4")};
  const int flex = joint("flex"), swing = joint("swing");
  flex_dof_ = m->jnt_dofadr[flex];
  flex_qpos_ = m->jnt_qposadr[flex];
  swing_dof_ = m->jnt_dofadr[swing];
  swing_qpos_ = m->jnt_qposadr[swing];
  tip_site_ = Require(m, mjOBJ_SITE, "tip");
  payload_body_ = Require(m, mjOBJ_BODY, "payload");
  const char* acts[] = {"main", "knuckle", "tele1", "tele2", "tele3", "tele4"};
  for (int i = 0; i < 6; ++i) actuators_[i] = Require(m, mjOBJ_ACTUATOR, acts[i]);
  hydraulic_ = m->actuator_plugin[actuators_[0]] >= 0;
  if (hydraulic_) {
    const char* sensors[] = {"main_cylinder", "knuckle_cylinder", "telescope_cylinders"};
    for (int i = 0; i < 3; ++i) {
      cylinder_sensors_[i] = Require(m, mjOBJ_SENSOR, sensors[i]);
      if (m->sensor_dim[cylinder_sensors_[i]] != 3) {
        throw InputError(fmt::format("sensor '{}' must be the plugin sensor of its circuit (3 values)", sensors[i]));
      }
    }
  }
  for (int i = 0; i < 2; ++i) {
    const char* linkage = i == 0 ? "main" : "knuckle";
    int j = 0;
    for (const char* part : {"rocker", "coupler", "rod"}) {
      pin_sites_[i][j++] = Require(m, mjOBJ_SITE, fmt::format("{}_pin_{}", linkage, part).c_str());
    }
  }
  nominal_payload_ = m->body_mass[payload_body_];
  for (int i = 0; i < 3; ++i) nominal_inertia_[i] = m->body_inertia[3 * payload_body_ + i];

}

CraneModel::LinkageParts CraneModel::MakeParts(const mjModel* m, const char* name,
                                               const kinematics::LinkageLayout& layout,
                                               const kinematics::CylinderRange& range, const char* parent) {
  auto mocap = [&](const char* part) {
    const std::string body = fmt::format("{}_{}", name, part);
    const int id = m->body_mocapid[Require(m, mjOBJ_BODY, body.c_str())];
    if (id < 0) throw InputError(fmt::format("body '{}' must be a mocap body (drawn, placed by the kinematics)", body));
    return id;
  };
  LinkageParts p{};
  p.boom_joint = Require(m, mjOBJ_JOINT, name);
  p.boom_body = m->jnt_bodyid[p.boom_joint];
  p.parent_body = Require(m, mjOBJ_BODY, parent);
  p.rocker = mocap("rocker");
  p.coupler = mocap("coupler");
  p.barrel = mocap("barrel");
  p.rod = mocap("rod");
  // The MJCF draws each linkage at zero joint angle; the parts' angles there
  // are the references their poses are measured from.
  const double lo = range.reference_length + range.min_position, hi = range.reference_length + range.max_position;
  const auto l0 = kinematics::PinLengthExact(layout.lengths, 0.0, lo, hi);
  const auto a = l0 ? kinematics::Assemble(layout, *l0) : std::nullopt;
  if (!a) throw InputError(fmt::format("the {} linkage does not close at zero joint angle", name));
  p.rocker_ref = Direction(a->R - a->O);
  p.coupler_ref = Direction(a->R - a->S);
  p.barrel_ref = Direction(a->R - a->P);
  p.rod_ref = *l0 - range.reference_length;
  return p;
}

void CraneModel::PoseLinkage(const mjModel* m, mjData* d, const kinematics::LinkageLayout& layout,
                             const kinematics::CylinderRange& range, const LinkageParts& parts) const {
  const double angle = d->qpos[m->jnt_qposadr[parts.boom_joint]];
  // A joint pressed slightly past its stop is drawn at the stop.
  const double lo = range.reference_length + range.min_position, hi = range.reference_length + range.max_position;
  const auto a_lo = kinematics::JointAngle(layout.lengths, lo), a_hi = kinematics::JointAngle(layout.lengths, hi);
  if (!a_lo || !a_hi) return;
  const auto pin = kinematics::PinLengthExact(layout.lengths, std::clamp(angle, *a_lo, *a_hi), lo, hi);
  const auto p = pin ? kinematics::Assemble(layout, *pin) : std::nullopt;
  if (!p) return;
  const mjtNum* frame_pos = d->xpos + 3 * parts.parent_body;
  const mjtNum* frame_quat = d->xquat + 4 * parts.parent_body;
  // Places a part drawn in the parent's plane frame at origin o, turned by phi about -y.
  auto place = [&](int mocap, const Eigen::Vector2d& o, double phi) {
    const mjtNum local[3] = {o.x(), 0.0, o.y()};
    const mjtNum turn[4] = {std::cos(phi / 2), 0.0, -std::sin(phi / 2), 0.0};
    mju_rotVecQuat(d->mocap_pos + 3 * mocap, local, frame_quat);
    mju_addTo3(d->mocap_pos + 3 * mocap, frame_pos);
    mju_mulQuat(d->mocap_quat + 4 * mocap, frame_quat, turn);
  };
  const Eigen::Vector2d axis = (p->R - p->P).normalized();
  const double barrel = Direction(p->R - p->P) - parts.barrel_ref;
  place(parts.rocker, p->O, Direction(p->R - p->O) - parts.rocker_ref);
  place(parts.coupler, p->S, Direction(p->R - p->S) - parts.coupler_ref);
  place(parts.barrel, p->P, barrel);
  place(parts.rod, p->P + axis * (*pin - range.reference_length - parts.rod_ref), barrel);
}

void CraneModel::PoseLinkages(const mjModel* m, mjData* d) const {
  mj_kinematics(m, d);
  PoseLinkage(m, d, geometry_.main, geometry_.main_range, main_);
  PoseLinkage(m, d, geometry_.knuckle, geometry_.knuckle_range, knuckle_);
  mj_kinematics(m, d);
}

void CraneModel::SetPose(const mjModel* m, mjData* d, const kinematics::CylinderPositions& x, double flex) const {
  auto boom_angle = [&](const kinematics::LinkageLayout& layout, double pin_length) {
    const auto p = kinematics::Assemble(layout, pin_length);
    if (!p) throw InputError(fmt::format("a linkage cannot close at pin length {} m", pin_length));
    return p->joint_angle;
  };
  d->qpos[m->jnt_qposadr[main_.boom_joint]] = boom_angle(geometry_.main, kinematics::MainPinLength(geometry_, x.x_m));
  d->qpos[m->jnt_qposadr[knuckle_.boom_joint]] =
      boom_angle(geometry_.knuckle, kinematics::KnucklePinLength(geometry_, x.x_k));
  const auto stages = kinematics::TelescopeSequence(geometry_, x.x_t);
  for (int i = 0; i < 4; ++i) d->qpos[m->jnt_qposadr[tele_[i]]] = stages[i];
  d->qpos[flex_qpos_] = flex;
  const double boom = d->qpos[m->jnt_qposadr[main_.boom_joint]] + d->qpos[m->jnt_qposadr[knuckle_.boom_joint]];
  d->qpos[swing_qpos_] = -(boom + flex);  // rope plumb
  mju_zero(d->qvel, m->nv);
  if (m->na) mju_zero(d->act, m->na);
  if (hydraulic_) {
    // Valves neutral; the pressures are HoldWithActuators' to set.
    for (int a : actuators_) d->ctrl[a] = 0.0;
  } else {
    // Servos (mjcf/crane_servo.xml) hold the angles and stages.
    d->ctrl[actuators_[0]] = d->qpos[m->jnt_qposadr[main_.boom_joint]];
    d->ctrl[actuators_[1]] = d->qpos[m->jnt_qposadr[knuckle_.boom_joint]];
    for (int i = 0; i < 4; ++i) d->ctrl[actuators_[2 + i]] = stages[i];
  }
  PoseLinkages(m, d);
}

CraneModel::CylinderReading CraneModel::Reading(const mjModel* m, const mjData* d, int circuit) const {
  const int s = cylinder_sensors_.at(circuit);
  if (s < 0) throw InputError("the model has no hydraulic sensors (is it crane_servo.xml?)");
  const mjtNum* v = d->sensordata + m->sensor_adr[s];
  return {v[0], v[1], v[2]};
}

kinematics::TipPosition CraneModel::Tip(const mjData* d) const {
  return {d->site_xpos[3 * tip_site_], d->site_xpos[3 * tip_site_ + 2]};
}

double CraneModel::PinMismatch(const mjModel*, const mjData* d) const {
  double worst = 0.0;
  for (const auto& s : pin_sites_)
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b)
        worst = std::max(worst, static_cast<double>(mju_dist3(d->site_xpos + 3 * s[a], d->site_xpos + 3 * s[b])));
  return worst;
}

void CraneModel::SetPayload(mjModel* m, mjData* d, double mass) const {
  if (!(mass >= 0.0) || !std::isfinite(mass)) throw InputError(fmt::format("payload mass {} kg is not >= 0", mass));
  const double scale = nominal_payload_ > 0 ? mass / nominal_payload_ : 0.0;
  m->body_mass[payload_body_] = mass;
  for (int i = 0; i < 3; ++i) m->body_inertia[3 * payload_body_ + i] = nominal_inertia_[i] * scale;
  mj_setConst(m, d);
}

}  // namespace crane::sim
