#include "sim/analysis.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <fmt/format.h>
#include <vector>

#include "plugins/hydraulic_plugins.h"
#include "sim/linearize.h"

namespace crane::sim {
namespace {

// b-side pressure of a cylinder held at rest [Pa] (docs/model.md).
constexpr double kRestPressureB = 10e5;

// Generalized force left over on the flexible joint and the rope [N m].
Eigen::Vector2d Residual(const mjModel* m, mjData* d, const CraneModel& c) {
  mj_forward(m, d);
  auto r = [&](int dof) { return d->qfrc_passive[dof] + d->qfrc_actuator[dof] - d->qfrc_bias[dof]; };
  return {r(c.flex_dof()), r(c.swing_dof())};
}

// Restores a model's flags or payload when a measurement ends, however it ends.
struct DisableLimits {
  mjModel* m;
  int saved;
  explicit DisableLimits(mjModel* model) : m(model), saved(model->opt.disableflags) {
    m->opt.disableflags |= mjDSBL_LIMIT;
  }
  ~DisableLimits() { m->opt.disableflags = saved; }
};

}  // namespace

StaticState SolveStatic(const mjModel* m, mjData* d, const CraneModel& c, const kinematics::CylinderPositions& x) {
  c.SetPose(m, d, x);
  const int qf = m->jnt_qposadr[m->dof_jntid[c.flex_dof()]];
  const int qs = m->jnt_qposadr[m->dof_jntid[c.swing_dof()]];
  // Newton on (flex, rope angle); the two are independent of the held linkages.
  for (int it = 0; it < 50; ++it) {
    const Eigen::Vector2d r = Residual(m, d, c);
    if (r.norm() < 1e-7) break;
    Eigen::Matrix2d J;
    const double h = 1e-7;
    for (int k = 0; k < 2; ++k) {
      const int q = k == 0 ? qf : qs;
      d->qpos[q] += h;
      J.col(k) = (Residual(m, d, c) - r) / h;
      d->qpos[q] -= h;
    }
    const Eigen::Vector2d step = J.fullPivLu().solve(-r);
    d->qpos[qf] += step(0);
    d->qpos[qs] += step(1);
  }
  const Eigen::Vector2d r = Residual(m, d, c);
  if (!(r.norm() < 1e-5)) {
    throw InputError(fmt::format("no static equilibrium found at x = [{}, {}, {}] (residual {} N m)", x.x_m, x.x_k,
                                 x.x_t, r.norm()));
  }
  return {c.Tip(d), d->qpos[qf]};
}

EquilibriumDeflection SolveEquilibriumDeflection(mjModel* m, mjData* d, const CraneModel& c,
                                                 const kinematics::CylinderPositions& x, double payload) {
  const double saved = m->body_mass[c.payload_body()];
  struct Restore {
    mjModel* m; mjData* d; const CraneModel& c; double mass;
    ~Restore() { c.SetPayload(m, d, mass); }
  } restore{m, d, c, saved};
  c.SetPayload(m, d, 0.0);
  const auto unloaded = SolveStatic(m, d, c, x);
  c.SetPayload(m, d, payload);
  const auto loaded = SolveStatic(m, d, c, x);
  return {metrics::DeflectionMm(loaded.tip.x, unloaded.tip.x), metrics::DeflectionMm(loaded.tip.z, unloaded.tip.z)};
}

double HoldWithActuators(const mjModel* m, mjData* d, const CraneModel& c) {
  mj_forward(m, d);
  const int nv = m->nv;
  const auto& acts = c.actuators();
  // Unknowns: one force per actuator; equations: qacc = 0 on every dof.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(nv, 6);
  for (int i = 0; i < 6; ++i) {
    const int dof = m->jnt_dofadr[m->actuator_trnid[2 * acts[i]]];
    A(dof, i) = m->actuator_gear[6 * acts[i]];
  }
  Eigen::VectorXd b(nv);
  for (int v = 0; v < nv; ++v) b(v) = d->qfrc_bias[v] - d->qfrc_passive[v];
  const Eigen::VectorXd f = A.completeOrthogonalDecomposition().solve(b);
  if (c.hydraulic()) {
    // Pressures that give these forces at rest, valves closed, b-sides at the
    // rest pressure a stopped cylinder keeps (docs/model.md).
    bool ok = plugins::HoldCylinder(m, d, acts[0], f(0), kRestPressureB) &&
              plugins::HoldCylinder(m, d, acts[1], f(1), kRestPressureB) &&
              plugins::HoldTelescope(m, d, acts[2], {f(2), f(3), f(4), f(5)}, kRestPressureB);
    if (!ok) throw InputError("the crane's actuators are not the hydraulic plugins they claim to be");
    for (int a : acts) d->ctrl[a] = 0.0;
    mj_forward(m, d);
    // What is left on the booms, flex and rope [N m]. The stages are left
    // out: their imbalance, below the stages' friction, is carried by it or
    // by the stops.
    double r2 = 0.0;
    for (int v = 0; v < nv; ++v) {
      bool stage = false;
      for (int i = 2; i < 6; ++i) stage |= v == m->jnt_dofadr[m->actuator_trnid[2 * acts[i]]];
      const double r = d->qfrc_actuator[v] - d->qfrc_bias[v] + d->qfrc_passive[v];
      if (!stage) r2 += r * r;
    }
    return std::sqrt(r2);
  }
  for (int i = 0; i < 6; ++i) {
    const int a = acts[i];
    // Affine actuator: force = gain * ctrl + bias0 + bias1 * length + bias2 * velocity.
    const double gain = m->actuator_gainprm[mjNGAIN * a];
    const double bias = m->actuator_biasprm[mjNBIAS * a] + m->actuator_biasprm[mjNBIAS * a + 1] * d->actuator_length[a];
    d->ctrl[a] = (f(i) - bias) / gain;
  }
  return (A * f - b).norm();
}

Mode FirstVerticalMode(mjModel* m, mjData* d, const CraneModel& c, const kinematics::CylinderPositions& x) {
  // Stages rest where the servos hold them; an end stop touched exactly would
  // make the finite differences one-sided.
  DisableLimits no_limits(m);
  SolveStatic(m, d, c, x);
  const double residual = HoldWithActuators(m, d, c);
  if (!(residual < 1e-3)) throw InputError(fmt::format("actuators cannot hold the pose (residual {})", residual));
  mj_forward(m, d);

  const int nv = m->nv;

  Eigen::MatrixXd M(nv, nv);
  mj_fullM(m, d, M.data());  // symmetric, so row/column order does not matter
  std::vector<mjtNum> jz(3 * nv);
  mj_jacSite(m, d, jz.data(), nullptr, c.tip_site());
  Eigen::Map<const Eigen::RowVectorXd> Jz(jz.data() + 2 * nv, nv);
  // The stability analysis's linearization (after M and Jz: it evaluates perturbed states in d), and
  // d held at the pose again for the caller.
  const Eigen::MatrixXd Ad = LinearizeStep(m, d, c).a;
  mj_forward(m, d);

  const EigenSystem es = BalancedEigen(Ad, true);
  const double h = m->opt.timestep;
  const VerticalModeChoice pick = MostVerticalMode(es.values, es.vectors, M, Jz, h);
  if (pick.index < 0) throw InputError("no underdamped mode below 100 rad/s");
  const std::complex<double> lambda = std::log(es.values(pick.index)) / h;
  const double omega = std::abs(lambda);
  return {omega, -lambda.real() / omega, 1.0 / pick.share};
}

VerticalModeChoice MostVerticalMode(const Eigen::VectorXcd& values, const Eigen::MatrixXcd& vectors,
                                    const Eigen::MatrixXd& mass, const Eigen::RowVectorXd& jz, double h,
                                    double min_omega) {
  const int nv = static_cast<int>(mass.rows());
  VerticalModeChoice best;
  for (int i = 0; i < values.size(); ++i) {
    const std::complex<double> mu = values(i);
    if (std::abs(mu) < 1e-12) continue;
    const std::complex<double> lambda = std::log(mu) / h;
    const double omega = std::abs(lambda);
    // One of each pair, underdamped, structural (and above min_omega: not a drift cluster at z = 1).
    if (lambda.imag() <= 1e-6 || omega > 100.0 || omega < min_omega) continue;
    const Eigen::VectorXcd vq = vectors.col(i).head(nv);
    const double energy = (vq.adjoint() * mass.cast<std::complex<double>>() * vq)(0).real();
    const double share = std::norm(jz.cast<std::complex<double>>().dot(vq.conjugate())) / energy;  // |jz v|^2
    if (share > best.share) best = {i, share};
  }
  return best;
}

GeometryCheck CheckGeometry(const mjModel* m, mjData* d, const CraneModel& c, const kinematics::CraneGeometry& against,
                            int n) {
  const auto& g = c.geometry();
  GeometryCheck out{0, 0, 0};
  auto at = [n](double lo, double hi, int i) { return lo + (hi - lo) * i / std::max(1, n - 1); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const kinematics::CylinderPositions x{
            at(g.main_range.min_position, g.main_range.max_position, i),
            at(g.knuckle_range.min_position, g.knuckle_range.max_position, j),
            at(g.telescope_retracted, g.TelescopeMax(), k)};
        c.SetPose(m, d, x, 0.0);
        const auto tip = c.Tip(d);
        const auto fk = kinematics::TipOf(against, x);
        if (!fk) throw InputError("kinematics has no tip inside the strokes");
        out.fk_max_error = std::max(out.fk_max_error, std::hypot(tip.x - fk->x, tip.z - fk->z));
        out.pin_max_mismatch = std::max(out.pin_max_mismatch, c.PinMismatch(m, d));
        ++out.poses;
      }
  return out;
}

}  // namespace crane::sim
