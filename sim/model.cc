#include "sim/model.h"

#include <cmath>
#include <fmt/format.h>
#include <numbers>

#ifndef CRANE_MJCF_DIR
#error "CRANE_MJCF_DIR must name the folder of the shipped MJCF"
#endif

namespace crane::sim {
namespace {

double Direction(const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); }
double Wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

int Require(const mjModel* m, mjtObj type, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) {
    throw ModelError(fmt::format("the model has no {} named '{}' (is it the crane MJCF?)",
                                 mju_type2Str(type), name));
  }
  return id;
}

}  // namespace

std::string DefaultModelPath() { return std::string(CRANE_MJCF_DIR) + "/crane.xml"; }

ModelPtr LoadModel(const std::string& path) {
  char error[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (!m) throw ModelError(fmt::format("{}: cannot load the model: {}", path, error));
  return ModelPtr(m);
}

Follower EvalFollower(const mjModel* m, int e, double q2) {
  const mjtNum* c = m->eq_data + mjNEQDATA * e;
  const double x = q2 - m->qpos0[m->jnt_qposadr[m->eq_obj2id[e]]];
  return {m->qpos0[m->jnt_qposadr[m->eq_obj1id[e]]] + c[0] + x * (c[1] + x * (c[2] + x * (c[3] + x * c[4]))),
          c[1] + x * (2 * c[2] + x * (3 * c[3] + x * 4 * c[4]))};
}

DataPtr MakeData(const mjModel* m) {
  mjData* d = mj_makeData(m);
  if (!d) throw ModelError("mj_makeData failed (out of memory?)");
  return DataPtr(d);
}

Crane::Crane(const mjModel* m, const kinematics::CraneGeometry& g) : geometry_(g) {
  auto joint = [&](const char* n) { return Require(m, mjOBJ_JOINT, n); };
  main_ = {joint("main"), joint("main_rocker"), joint("main_coupler"), joint("main_barrel"), joint("main_rod")};
  knuckle_ = {joint("knuckle"), joint("knuckle_rocker"), joint("knuckle_coupler"), joint("knuckle_barrel"),
              joint("knuckle_rod")};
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
  int k = 0;
  for (const char* linkage : {"main", "knuckle"}) {
    for (const char* part : {"rocker", "coupler", "barrel", "rod"}) {
      const std::string name = fmt::format("{}_{}_follows", linkage, part);
      followers_[k] = Require(m, mjOBJ_EQUALITY, name.c_str());
      if (m->eq_type[followers_[k]] != mjEQ_JOINT) throw ModelError(fmt::format("equality '{}' must be a joint equality", name));
      ++k;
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

  // The MJCF draws each linkage at zero joint angle; the body angles there are
  // the references that qpos is measured from.
  auto reference = [](const kinematics::LinkageLayout& layout, const kinematics::CylinderRange& r,
                      const char* what) {
    const double lo = r.reference_length + r.min_position, hi = r.reference_length + r.max_position;
    const auto l0 = kinematics::PinLengthExact(layout.lengths, 0.0, lo, hi);
    const auto p = l0 ? kinematics::Assemble(layout, *l0) : std::nullopt;
    if (!p) throw ModelError(fmt::format("the {} linkage does not close at zero joint angle", what));
    return LinkageReference{Direction(p->R - p->O), Direction(p->R - p->S), Direction(p->R - p->P)};
  };
  main_ref_ = reference(geometry_.main, geometry_.main_range, "main");
  knuckle_ref_ = reference(geometry_.knuckle, geometry_.knuckle_range, "knuckle");
}

void Crane::SetLinkage(const mjModel* m, mjData* d, const kinematics::LinkageLayout& layout,
                       const LinkageJoints& j, const LinkageReference& ref, double pin_length,
                       double sensor_position, Linkages linkages) const {
  const auto p = kinematics::Assemble(layout, pin_length);
  if (!p) throw ModelError(fmt::format("a linkage cannot close at pin length {} m", pin_length));
  auto q = [&](int joint) -> mjtNum& { return d->qpos[m->jnt_qposadr[joint]]; };
  q(j.boom) = p->joint_angle;
  if (linkages == Linkages::kExact) {
    q(j.rocker) = Wrap(Direction(p->R - p->O) - ref.rocker);
    // The coupler hangs from the boom, so its angle is relative to the boom's.
    q(j.coupler) = Wrap(Direction(p->R - p->S) - p->joint_angle - ref.coupler);
    q(j.barrel) = Wrap(Direction(p->R - p->P) - ref.barrel);
    q(j.rod) = sensor_position;
    return;
  }
  // The follower equalities of this boom.
  for (int e : followers_) {
    if (m->eq_obj2id[e] == j.boom) q(m->eq_obj1id[e]) = EvalFollower(m, e, p->joint_angle).q1;
  }
}

void Crane::SetPose(const mjModel* m, mjData* d, const kinematics::CylinderPositions& x, double flex,
                    Linkages linkages) const {
  SetLinkage(m, d, geometry_.main, main_, main_ref_, kinematics::MainPinLength(geometry_, x.x_m), x.x_m, linkages);
  SetLinkage(m, d, geometry_.knuckle, knuckle_, knuckle_ref_, kinematics::KnucklePinLength(geometry_, x.x_k), x.x_k,
             linkages);
  const auto stages = kinematics::TelescopeSequence(geometry_, x.x_t);
  for (int i = 0; i < 4; ++i) d->qpos[m->jnt_qposadr[tele_[i]]] = stages[i];
  d->qpos[flex_qpos_] = flex;
  const double boom = d->qpos[m->jnt_qposadr[main_.boom]] + d->qpos[m->jnt_qposadr[knuckle_.boom]];
  d->qpos[swing_qpos_] = -(boom + flex);  // rope plumb
  mju_zero(d->qvel, m->nv);
  if (m->na) mju_zero(d->act, m->na);
  // Until the hydraulic plugins land, servos on the boom joints hold the angles.
  d->ctrl[actuators_[0]] = d->qpos[m->jnt_qposadr[main_.boom]];
  d->ctrl[actuators_[1]] = d->qpos[m->jnt_qposadr[knuckle_.boom]];
  for (int i = 0; i < 4; ++i) d->ctrl[actuators_[2 + i]] = stages[i];
}

kinematics::TipPosition Crane::Tip(const mjData* d) const {
  return {d->site_xpos[3 * tip_site_], d->site_xpos[3 * tip_site_ + 2]};
}

double Crane::PinMismatch(const mjModel*, const mjData* d) const {
  double worst = 0.0;
  for (const auto& s : pin_sites_)
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b)
        worst = std::max(worst, static_cast<double>(mju_dist3(d->site_xpos + 3 * s[a], d->site_xpos + 3 * s[b])));
  return worst;
}

void Crane::SetPayload(mjModel* m, mjData* d, double mass) const {
  if (!(mass >= 0.0) || !std::isfinite(mass)) throw ModelError(fmt::format("payload mass {} kg is not >= 0", mass));
  const double scale = nominal_payload_ > 0 ? mass / nominal_payload_ : 0.0;
  m->body_mass[payload_body_] = mass;
  for (int i = 0; i < 3; ++i) m->body_inertia[3 * payload_body_ + i] = nominal_inertia_[i] * scale;
  mj_setConst(m, d);
}

}  // namespace crane::sim
