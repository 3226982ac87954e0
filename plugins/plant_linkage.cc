#include "plugins/plant_linkage.h"

#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <vector>

#include "plugins/attributes.h"

namespace crane::plugins {
namespace {

// The numeric's values, checked for size and range; `what` names each value.
std::vector<double> Numeric(const mjModel* m, const std::string& name, const std::vector<const char*>& what,
                            double lo, double hi) {
  const int id = mj_name2id(m, mjOBJ_NUMERIC, name.c_str());
  if (id < 0) {
    throw InputError(fmt::format("the model has no <numeric name=\"{}\"> (custom, the plant's linkage; "
                                  "see mjcf/crane_structure.xml)", name));
  }
  const int n = m->numeric_size[id];
  if (n != static_cast<int>(what.size())) {
    throw InputError(fmt::format("<numeric name=\"{}\"> has {} values, needs {} ({})", name, n, what.size(),
                                  fmt::join(what, ", ")));
  }
  std::vector<double> v(m->numeric_data + m->numeric_adr[id], m->numeric_data + m->numeric_adr[id] + n);
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i]) || v[i] < lo || v[i] > hi) {
      throw InputError(fmt::format("<numeric name=\"{}\">: {} = {} is outside [{}, {}]", name, what[i], v[i], lo, hi));
    }
  }
  return v;
}

}  // namespace

PlantLinkage ReadPlantLinkage(const mjModel* m, const std::string& name) {
  const int joint = mj_name2id(m, mjOBJ_JOINT, name.c_str());
  if (joint < 0) throw InputError(fmt::format("the model has no joint named '{}' (the linkage's boom joint)", name));
  const int body = m->jnt_bodyid[joint];
  const double* jpos = m->jnt_pos + 3 * joint;
  if (jpos[0] != 0.0 || jpos[1] != 0.0 || jpos[2] != 0.0) {
    throw InputError(fmt::format("joint '{}' must sit at its body's origin (the linkage's boom joint Q)", name));
  }
  const auto l = Numeric(m, name + "_linkage", {"la", "lb", "lc", "ld", "lf", "lg", "offset"}, -10.0, 10.0);
  for (int i = 0; i < 6; ++i) {
    if (!(l[i] > 0.0)) throw InputError(fmt::format("<numeric name=\"{}_linkage\">: length {} = {} m is not > 0",
                                                     name, i + 1, l[i]));
  }
  const auto base = Numeric(m, name + "_linkage_base", {"base direction [rad]"}, -10.0, 10.0);
  const auto c = Numeric(m, name + "_cylinder",
                         {"reference length [m]", "retracted stop [m]", "extended stop [m]"}, -10.0, 10.0);
  if (!(c[0] > 0.0) || !(c[1] < c[2]) || !(c[0] + c[1] > 0.0)) {
    throw InputError(fmt::format("<numeric name=\"{}_cylinder\"> = {} {} {}: needs a reference length > 0 and "
                                  "the retracted stop below the extended one", name, c[0], c[1], c[2]));
  }
  PlantLinkage p;
  p.layout.lengths = {l[0], l[1], l[2], l[3], l[4], l[5], l[6]};
  p.layout.joint = {m->body_pos[3 * body], m->body_pos[3 * body + 2]};
  p.layout.base_direction = base[0];
  p.range = {c[0], c[1], c[2]};
  for (double pin : {p.pin_min(), p.pin_max()}) {
    if (!kinematics::JointAngle(p.layout.lengths, pin)) {
      throw InputError(fmt::format("the {} linkage cannot close at pin length {} m (its stroke's end)", name, pin));
    }
  }
  return p;
}

double StageStroke(const mjModel* m, int j) {
  const char* name = m->names + m->name_jntadr[j];
  if (!m->jnt_limited[j] || m->jnt_range[2 * j] != 0.0 || !(m->jnt_range[2 * j + 1] > 0.0)) {
    throw InputError(fmt::format("joint '{}' needs range=\"0 stroke\" (the stage's stroke)", name));
  }
  return m->jnt_range[2 * j + 1];
}

double TelescopeZero(const mjModel* m, int first_stage_body, const std::string& site) {
  const int s = mj_name2id(m, mjOBJ_SITE, site.c_str());
  if (s < 0) throw InputError(fmt::format("the model has no site named '{}' (the telescope's tip)", site));
  double pos[3] = {m->site_pos[3 * s], m->site_pos[3 * s + 1], m->site_pos[3 * s + 2]};
  // Up the tree to the first stage: each frame between only translates (a stage's slide joint at 0).
  for (int b = m->site_bodyid[s]; b != first_stage_body; b = m->body_parentid[b]) {
    const mjtNum* q = m->body_quat + 4 * b;
    if (b == 0 || q[0] != 1.0 || q[1] != 0.0 || q[2] != 0.0 || q[3] != 0.0) {
      throw InputError(fmt::format("site '{}' must sit on a stage of the telescope, in unrotated frames", site));
    }
    for (int k = 0; k < 3; ++k) pos[k] += m->body_pos[3 * b + k];
  }
  if (std::abs(pos[1]) > 1e-9 || std::abs(pos[2]) > 1e-9) {
    throw InputError(fmt::format("site '{}' must lie on the telescope's axis (x of its first stage), eq. 1", site));
  }
  return pos[0];
}

}  // namespace crane::plugins
