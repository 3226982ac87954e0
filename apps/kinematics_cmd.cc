// crane kinematics: the analytic chain of controller/kinematics from the
// command line (no MuJoCo).
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "apps/cli.h"
#include "controller/kinematics/nominal.h"

namespace crane::apps {

namespace {
struct Options {
  double xm = NAN, xk = NAN, xt = NAN;
  std::string tip;
  bool json = false;
};
}  // namespace

Action AddKinematics(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  const auto& g = controller::NominalGeometry();
  sub.footer(fmt::format(
      "Coordinates: cylinder positions are position-sensor coordinates, the pin-to-pin length minus a\n"
      "reference length ({:.3f} m main, {:.3f} m knuckle), as in the paper's laboratory path (section 7).\n"
      "Strokes: x_m [{:.3f}, {:.3f}] m, x_k [{:.3f}, {:.3f}] m, x_t [{:.3f}, {:.3f}] m (x_t of eq. 1).",
      g.main_range.reference_length, g.knuckle_range.reference_length, g.main_range.min_position,
      g.main_range.max_position, g.knuckle_range.min_position, g.knuckle_range.max_position, g.telescope_retracted,
      g.TelescopeMax()));
  sub.add_option("--xm", o->xm, "Main cylinder position [m]");
  sub.add_option("--xk", o->xk, "Knuckle cylinder position [m]");
  sub.add_option("--xt", o->xt, "Telescope length x_t [m]")->required();
  sub.add_option("--tip", o->tip, "Inverse: tip position X,Z [m]; prints the cylinder positions that reach it");
  sub.add_flag("--json", o->json, "Print JSON");
  return [o, &g]() -> int {
    using kinematics::CylinderPositions;
    nlohmann::ordered_json out;
    CylinderPositions x;
    if (!o->tip.empty()) {
      if (!std::isnan(o->xm) || !std::isnan(o->xk)) throw InputError("--tip takes only --xt, not --xm/--xk");
      const auto t = ParseList("--tip", o->tip, 2);
      const auto q = kinematics::InverseKinematics(g.dh, {t[0], t[1]}, o->xt);
      if (!q) throw InputError(fmt::format("--tip {}: out of reach with x_t = {} m", o->tip, o->xt));
      const auto exact = kinematics::JointsToCylinders(g, *q, kinematics::InverseMethod::kExact);
      if (!exact) {
        throw InputError(fmt::format("--tip {}: needs joint angles ({:.4f}, {:.4f}) rad outside the cylinders' strokes",
                                     o->tip, q->theta_m, q->theta_k));
      }
      x = *exact;
      const auto poly = kinematics::JointsToCylinders(g, *q, kinematics::InverseMethod::kPolynomial);
      out["x_m"] = x.x_m;
      out["x_k"] = x.x_k;
      out["x_t"] = x.x_t;
      out["polynomial"] = {{"x_m", poly->x_m}, {"x_k", poly->x_k}};
    } else {
      if (std::isnan(o->xm) || std::isnan(o->xk)) throw InputError("give --xm, --xk and --xt (or --tip X,Z and --xt)");
      x = {o->xm, o->xk, o->xt};
    }
    if (const auto err = kinematics::CheckStroke(g, x); !err.empty()) throw InputError(err);
    const auto q = kinematics::CylindersToJoints(g, x);
    if (!q) throw InputError("the linkages cannot close at these positions");
    const auto tip = kinematics::ForwardKinematics(g.dh, q->theta_m, q->theta_k, q->x_t);
    out["coordinates"] = "sensor: pin-to-pin length minus reference length";
    out["length_m"] = {{"main", kinematics::MainPinLength(g, x.x_m)},
                       {"knuckle", kinematics::KnucklePinLength(g, x.x_k)}};
    out["theta_m_rad"] = q->theta_m;
    out["theta_k_rad"] = q->theta_k;
    out["tip_x_m"] = tip.x;
    out["tip_z_m"] = tip.z;
    if (o->json) {
      fmt::print("{}\n", out.dump(2));
    } else {
      if (!o->tip.empty())
        fmt::print("cylinders (sensor)  x_m {:.6f}  x_k {:.6f}  x_t {:.6f} m\n", x.x_m, x.x_k, x.x_t);
      fmt::print("pin-to-pin length   main {:.6f}  knuckle {:.6f} m\n", out["length_m"]["main"].get<double>(),
                 out["length_m"]["knuckle"].get<double>());
      fmt::print("joint angles        theta_m {:.6f}  theta_k {:.6f} rad\n", q->theta_m, q->theta_k);
      fmt::print("tip                 x {:.6f}  z {:.6f} m\n", tip.x, tip.z);
    }
    return 0;
  };
}

}  // namespace crane::apps
