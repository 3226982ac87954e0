#include "sim/linearize.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

namespace crane::sim {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Balancing (Parlett and Reinsch, as LAPACK's dgebal without permutations):
// a diagonal d of powers of 2 such that d^-1 m d has rows and columns of
// like norms. The state mixes Pa (1e7) with rad: unbalanced, the QR
// algorithm's rounding (1e-16 of the largest entry, ~1e9 Pa/rad) swamps the
// small couplings (1e-9 rad/s per Pa) and moves the lightly damped modes by
// several percent of their damping.
Eigen::VectorXd BalanceScaling(Eigen::MatrixXd a) {
  const int n = static_cast<int>(a.rows());
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  constexpr double kRadix = 2.0;
  for (bool done = false; !done;) {
    done = true;
    for (int i = 0; i < n; ++i) {
      double c = 0.0, r = 0.0;
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        c += std::abs(a(j, i));
        r += std::abs(a(i, j));
      }
      if (c == 0.0 || r == 0.0) continue;
      const double s = c + r;
      double f = 1.0;
      while (c < r / kRadix) f *= kRadix, c *= kRadix * kRadix;
      while (c > r * kRadix) f /= kRadix, c /= kRadix * kRadix;
      if ((c + r) / f < 0.95 * s) {
        done = false;
        d(i) *= f;
        a.row(i) /= f;
        a.col(i) *= f;
      }
    }
  }
  return d;
}

}  // namespace

// mjd_transitionFD perturbs every coordinate by one eps. The chamber
// pressures are ~1e7 Pa, where a double resolves 2e-9 Pa: a step of 1e-6
// would leave their columns with errors of 1e-3 (the difference of two
// rounded 1e7s over 2e-6), so they get their own call with 1 Pa (the valves'
// and the oil's nonlinearities are on the scale of 1e5 Pa; the columns agree
// within 1e-7 from 0.01 to 100 Pa). Everything else (angles, velocities,
// spools, the command, all near zero) gets 1e-6: the three stages the oil
// presses onto their stops sit 4-26 um deep in their soft limits, and a step
// of 1e-5 m lifts one off (its column then changes by 45%); from 1e-7 to
// 1e-6 the stages' columns agree within 2e-6 (every column within 2.5e-4,
// the spool rate's, which rounding limits).
StepJacobian LinearizeStep(const mjModel* m, mjData* d, const CraneModel& crane) {
  const int nv = m->nv, na = m->na, nu = m->nu, ns = 2 * nv + na, nsd = m->nsensordata;
  RowMajor A1(ns, ns), B1(ns, nu), C1(nsd, ns), D1(nsd, nu);
  RowMajor A2(ns, ns);
  mjd_transitionFD(m, d, kEpsMechanical, 1, A1.data(), B1.data(), C1.data(), D1.data());
  mjd_transitionFD(m, d, kEpsPressure, 1, A2.data(), nullptr, nullptr, nullptr);
  StepJacobian j{A1, B1, C1};
  std::vector<bool> pressure(na, false);
  for (int act : crane.actuators()) {
    if (m->actuator_actnum[act] != 4) continue;  // the telescope's stages 2-4 share stage 1's states
    for (int k : {2, 3}) pressure[m->actuator_actadr[act] + k] = true;  // CircuitState: spool, rate, p_a, p_b
  }
  for (int i = 0; i < na; ++i)
    if (pressure[i]) j.a.col(2 * nv + i) = A2.col(2 * nv + i);
  // The sensors' act columns by central differences through mj_forward:
  // mjd_transitionFD skips the position stage when it perturbs act, and the
  // plugins' sensors (position stage) read the chamber pressures from act,
  // so its C has zeros there.
  DataPtr work = MakeData(m);
  for (int i = 0; i < na; ++i) {
    const double eps = pressure[i] ? kEpsPressure : kEpsMechanical;
    Eigen::VectorXd y[2];
    for (int side = 0; side < 2; ++side) {
      mj_copyData(work.get(), m, d);
      work->act[i] += side == 0 ? eps : -eps;
      mj_forward(m, work.get());
      y[side] = Eigen::Map<const Eigen::VectorXd>(work->sensordata, nsd);
    }
    j.c.col(2 * nv + i) = (y[0] - y[1]) / (2.0 * eps);
  }
  return j;
}

EigenSystem BalancedEigen(const Eigen::MatrixXd& a, bool vectors) {
  const Eigen::VectorXd d = BalanceScaling(a);
  const Eigen::MatrixXd b = d.cwiseInverse().asDiagonal() * a * d.asDiagonal();
  Eigen::EigenSolver<Eigen::MatrixXd> es(b, vectors);
  EigenSystem out{es.eigenvalues(), {}};
  if (vectors) out.vectors = d.cast<std::complex<double>>().asDiagonal() * es.eigenvectors();
  return out;
}

}  // namespace crane::sim
