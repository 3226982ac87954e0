#include "studies/linear_loop.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "controller/filter/tip_frequency.h"
#include "controller/load_pressure.h"
#include "sim/analysis.h"
#include "sim/linearize.h"
#include "sim/model.h"
#include "sim/plant.h"

namespace crane::studies {

using namespace crane::sim;  // the plant

namespace {

int SensorAdr(const mjModel* m, const char* name) {
  const int id = mj_name2id(m, mjOBJ_SENSOR, name);
  if (id < 0) throw InputError(fmt::format("the model has no sensor '{}' (the stability analysis reads it)", name));
  return m->sensor_adr[id];
}

}  // namespace

std::complex<double> ToS(std::complex<double> z, double ts) { return std::log(z) / ts; }

LinearPlant LinearizePlant(const std::string& model_path, const kinematics::CylinderPositions& pose,
                           double payload_kg, double sample_time, double settle_s) {
  // The main valve without its overlap: eq. 66 inverts it (u~ = 0.001), so
  // valve and compensation together are the identity from the command to
  // the opening beyond 0.001; with the overlap in place the plant's Jacobian
  // in the spool would be zero at rest and the product 240 x 0.
  const scenario::PluginOverrides linear_valve{{"main", {{"deadband_scale", 0.0}}}};
  auto model = LoadModel(model_path, linear_valve);
  mjModel* m = model.get();
  auto data = MakeData(m);
  mjData* d = data.get();
  const CraneModel crane(m);
  if (!crane.hydraulic()) throw InputError("the stability analysis needs the hydraulic crane (mjcf/crane.xml)");

  RunSpec spec;
  spec.payload_kg = payload_kg;
  spec.from = spec.to = pose;
  PreparePlant(m, d, crane, spec);
  // As the impulse experiment's first seconds: the stages settle into their
  // stops' soft constraints, so that a perturbation of either sign keeps a
  // pressed stop active (an end stop touched exactly is one-sided).
  for (int a = 0; a < m->nu; ++a) d->ctrl[a] = 0.0;
  const double h = m->opt.timestep;
  const long settle = std::lround(settle_s / h);
  for (long i = 0; i < settle; ++i) mj_step(m, d);
  for (int w = 0; w < mjNWARNING; ++w) {
    if (d->warning[w].number > 0) throw InputError(fmt::format("the crane diverged settling at x_t = {} m", pose.x_t));
  }
  mj_forward(m, d);

  const int nv = m->nv, na = m->na, ns = 2 * nv + na;
  const StepJacobian step = LinearizeStep(m, d, crane);
  const Eigen::MatrixXd& A = step.a;
  const Eigen::MatrixXd& C = step.c;

  LinearPlant p;
  p.pose = pose;
  p.sample_time = sample_time;
  p.steps = static_cast<int>(std::lround(sample_time / h));
  if (p.steps < 1 || std::abs(p.steps * h - sample_time) > 1e-9) {
    throw InputError(
        fmt::format("the control period {} s is not a whole number of physics steps ({} s)", sample_time, h));
  }
  p.nv = nv;
  p.na = na;
  p.a_step = A;
  p.b_step = step.b.col(crane.actuators()[0]);
  // The period map: the command held over `steps` steps (zero-order hold,
  // as lockstep writes once per period), the Jacobians of each step the same
  // at rest: phi = A^N, gamma = (A^(N-1) + ... + A + I) B.
  p.phi = Eigen::MatrixXd::Identity(ns, ns);
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(ns, ns);
  for (int i = 0; i < p.steps; ++i) {
    sum += p.phi;
    p.phi = A * p.phi;
  }
  p.gamma = sum * p.b_step;
  // Sensors of the state before each step: y_k = C x_k (lockstep reads at
  // t, computes, and writes for the steps from t on: no delay of a cycle).
  const int main_adr = SensorAdr(m, "main_cylinder"), tip_adr = SensorAdr(m, "tip");
  const double ratio = controller::ControllerConfig{}.main_area_ratio;  // the controller's eq. 52
  p.c_pl = controller::LoadPressureBar(C.row(main_adr + 1), C.row(main_adr + 2), ratio);
  p.c_tip = C.row(tip_adr + 2);
  p.p_load_bar = controller::LoadPressureBar(d->sensordata[main_adr + 1], d->sensordata[main_adr + 2], ratio);
  p.mass.resize(nv, nv);
  mj_fullM(m, d, p.mass.data());  // symmetric: the storage order does not matter
  return p;
}

LinearCompensator LinearizeCompensator(double omega_f, double ts) {
  // AdaptiveBandpass::Step with omega_f held (x_t does not move; at rest the
  // states are [p0, 0, 0] and a change of omega_f multiplies zeros):
  //   y_hp' = a y_hp + a (p - x_prev),  y_lp' = a y_lp + (1 - a) y_hp',  x_prev' = p,
  //   u = -k_pL 2 y_lp'  (eq. 57 with the damping sign; the clamps inactive at rest).
  const double a = 1.0 / (1.0 + omega_f * ts);
  LinearCompensator c;
  c.omega_f = omega_f;
  c.a << 0.0, 0.0, 0.0,
         -a, a, 0.0,
         -(1.0 - a) * a, (1.0 - a) * a, a;
  c.b << 1.0, a, (1.0 - a) * a;
  c.c << 2.0 * (1.0 - a) * a, -2.0 * (1.0 - a) * a, -2.0 * a;
  c.d = -2.0 * (1.0 - a) * a;
  return c;
}

Eigen::MatrixXd ClosedLoop(const LinearPlant& p, const LinearCompensator& c, double k_pl) {
  const int ns = static_cast<int>(p.phi.rows());
  Eigen::MatrixXd m(ns + 3, ns + 3);
  m.topLeftCorner(ns, ns) = p.phi + p.gamma * (k_pl * c.d) * p.c_pl;
  m.topRightCorner(ns, 3) = p.gamma * (k_pl * c.c);
  m.bottomLeftCorner(3, ns) = c.b * p.c_pl;
  m.bottomRightCorner(3, 3) = c.a;
  return m;
}

Eigen::VectorXcd ClosedLoopEigenvalues(const LinearPlant& p, const LinearCompensator& c, double k_pl) {
  return BalancedEigen(ClosedLoop(p, c, k_pl), false).values;
}

SpectralRadius ClosedLoopRadius(const LinearPlant& p, const LinearCompensator& c, double k_pl) {
  const EigenSystem es = BalancedEigen(ClosedLoop(p, c, k_pl), false);
  SpectralRadius r;
  for (int i = 0; i < es.values.size(); ++i) {
    const std::complex<double> z = es.values(i);
    const std::complex<double> s = std::abs(z) > 0.0 ? ToS(z, p.sample_time) : std::complex<double>(-INFINITY);
    if (std::abs(s) < kDriftRate) {
      ++r.drift_modes;
      r.drift_growth = std::max(r.drift_growth, s.real());
      continue;
    }
    if (std::abs(z) > r.rho) r.rho = std::abs(z), r.dominant = z;
  }
  return r;
}

ModeEstimate ClosedLoopVerticalMode(const LinearPlant& p, const LinearCompensator& c, double k_pl) {
  const double ts = p.sample_time;
  const int nv = p.nv;
  // The open loop's, chosen as sim::FirstVerticalMode chooses (the tip's vertical share of the
  // mode's kinetic energy), above 1 rad/s: not the drift cluster at z = 1.
  const EigenSystem es = BalancedEigen(p.phi, true);
  const VerticalModeChoice pick = MostVerticalMode(es.values, es.vectors, p.mass, p.c_tip.head(nv), ts, 1.0);
  ModeEstimate out;
  if (pick.index < 0) return out;
  // Continuation: the closed-loop eigenvalue nearest the last, in small steps of k_pL.
  std::complex<double> z = es.values(pick.index);
  const int n = k_pl == 0.0 ? 0 : 200;
  for (int i = 1; i <= n; ++i) {
    const EigenSystem cl = BalancedEigen(ClosedLoop(p, c, k_pl * i / n), false);
    std::complex<double> next = z;
    double dist = INFINITY;
    for (int j = 0; j < cl.values.size(); ++j) {
      const std::complex<double> e = cl.values(j);
      if (std::abs(e - z) < dist) dist = std::abs(e - z), next = e;
    }
    z = next;
  }
  const std::complex<double> s = ToS(z, ts);
  out.z = z;
  out.omega = std::abs(s);
  out.damping_ratio = -s.real() / std::abs(s);
  return out;
}

}  // namespace crane::studies
