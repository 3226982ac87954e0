#include "scenario/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <algorithm>
#include <set>

#include "controller/kinematics/nominal.h"
#include "core/number.h"
#include "scenario/override_keys.h"

namespace crane::scenario {

int LineOf(const YAML::Node& n) { return std::max(1, n.Mark().line + 1); }

namespace {

// The three cylinder circuits, as the MJCF's plugin instances and the per-cylinder keys name them.
constexpr const char* kCylinders[3] = {"main", "knuckle", "telescope"};

// Strict access to one mapping: every key must be known, every value of its
// type and range; messages carry file:line and the key path.
class Map {
 public:
  Map(const YAML::Node& n, std::string path, const std::string& where, std::set<std::string> keys)
      : n_(n), path_(std::move(path)), where_(where) {
    if (!n.IsMap()) Fail(n, path_.empty() ? "(top level)" : path_, "expected a mapping of keys");
    std::set<std::string> seen;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) Fail(kv.first, path_.empty() ? "(top level)" : path_, "a key must be a plain word");
      const std::string key = kv.first.as<std::string>();
      if (!seen.insert(key).second) Fail(kv.first, Path(key), "given twice");
      if (kv.second.IsNull()) Fail(kv.first, Path(key), "has no value");
      if (!keys.count(key)) {
        std::string known;
        for (const auto& k : keys) known += (known.empty() ? "" : ", ") + k;
        Fail(kv.first, Path(key), fmt::format("unknown key (known here: {})", known));
      }
    }
  }
  [[noreturn]] void Fail(const YAML::Node& at, const std::string& key, const std::string& what) const {
    throw ScenarioError(fmt::format("{}:{}: {}: {}", where_, LineOf(at), key, what), key);
  }
  std::string Path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  bool Has(const std::string& key) const { return n_[key].IsDefined() && !n_[key].IsNull(); }
  YAML::Node Get(const std::string& key) const { return n_[key]; }
  const YAML::Node& node() const { return n_; }

  double Number(const std::string& key, double lo, double hi, const char* unit, std::optional<double> fallback,
                bool lo_open = false) const {
    if (!Has(key)) {
      if (fallback) return *fallback;
      Fail(n_, Path(key), "missing (required)");
    }
    return NumberAt(n_[key], Path(key), lo, hi, unit, lo_open);
  }
  double NumberAt(const YAML::Node& v, const std::string& key, double lo, double hi, const char* unit,
                  bool lo_open = false) const {
    const auto parsed = v.IsScalar() ? ParseNumber(v.Scalar()) : std::nullopt;  // core/number.h
    if (!parsed) {
      Fail(v, key, fmt::format("expected a number, found '{}'", v.IsScalar() ? v.Scalar() : std::string("a list or map")));
    }
    const double d = *parsed;
    if (d < lo || d > hi || (lo_open && d == lo)) {
      Fail(v, key, fmt::format("{} is outside {}{}, {}] {}", d, lo_open ? "(" : "[", lo, hi, unit));
    }
    return d;
  }
  bool Bool(const std::string& key, bool fallback) const {
    if (!Has(key)) return fallback;
    bool b = false;
    if (!n_[key].IsScalar() || !YAML::convert<bool>::decode(n_[key], b)) {
      Fail(n_[key], Path(key), fmt::format("expected true or false, found '{}'", n_[key].Scalar()));
    }
    return b;
  }
  std::string String(const std::string& key, std::optional<std::string> fallback) const {
    if (!Has(key)) {
      if (fallback) return *fallback;
      Fail(n_, Path(key), "missing (required)");
    }
    if (!n_[key].IsScalar()) Fail(n_[key], Path(key), "expected a string");
    return n_[key].Scalar();
  }
  std::array<double, 3> Triple(const std::string& key, double lo, double hi, const char* unit,
                               std::optional<std::array<double, 3>> fallback) const {
    if (!Has(key)) {
      if (fallback) return *fallback;
      Fail(n_, Path(key), "missing (required)");
    }
    const YAML::Node v = n_[key];
    if (!v.IsSequence() || v.size() != 3) Fail(v, Path(key), "expected a list of 3 numbers [main, knuckle, telescope]");
    std::array<double, 3> out{};
    for (int i = 0; i < 3; ++i) out[i] = NumberAt(v[i], fmt::format("{}[{}]", Path(key), i), lo, hi, unit);
    return out;
  }

 private:
  YAML::Node n_;
  std::string path_;
  const std::string& where_;
};

std::string Resolve(const std::string& p, const std::string& base_dir) {
  if (p.empty() || p == "default") return "";
  const std::filesystem::path path(p);
  return path.is_absolute() ? p : (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

}  // namespace

namespace {
Scenario ParseScenarioUnchecked(const YAML::Node& node, const std::string& where, const std::string& base_dir);
}

Scenario ParseScenario(const YAML::Node& node, const std::string& where, const std::string& base_dir) {
  try {
    return ParseScenarioUnchecked(node, where, base_dir);
  } catch (const YAML::Exception& e) {  // a shape the checks above did not foresee
    throw ScenarioError(fmt::format("{}:{}: {}", where, std::max(1, e.mark.line + 1), e.msg));
  }
}

namespace {
Scenario ParseScenarioUnchecked(const YAML::Node& node, const std::string& where, const std::string& base_dir) {
  const Map top(node, "", where,
                {"name", "duration", "payload", "model", "weights", "path", "impulses", "controller", "model_overrides",
                 "sensors", "deploy", "verdict"});
  Scenario sc;
  RunSpec& r = sc.run;
  r.name = top.String("name", std::nullopt);
  if (r.name.empty() || r.name.find_first_of("/\\ ") != std::string::npos) {
    top.Fail(top.Get("name"), "name", fmt::format("'{}' must be a non-empty word (no spaces or slashes)", r.name));
  }
  const RunSpec defaults;  // the one set of defaults (run_spec.h)
  r.payload_kg = top.Number("payload", 0.0, 5000.0, "kg", defaults.payload_kg);
  sc.model_path = Resolve(top.String("model", "default"), base_dir);
  sc.weights_path = Resolve(top.String("weights", "default"), base_dir);

  if (!top.Has("path")) top.Fail(node, "path", "missing (required)");
  const Map path(top.Get("path"), "path", where, {"from", "to", "start", "duration", "speed_fraction"});
  const auto& g = controller::NominalGeometry();
  auto point = [&](const std::string& key, std::optional<std::array<double, 3>> fallback) {
    const auto v = path.Triple(key, -100.0, 100.0, "m", fallback);
    const kinematics::CylinderPositions x{v[0], v[1], v[2]};
    const std::string bad = kinematics::CheckStroke(g, x);
    if (!bad.empty()) path.Fail(path.Get(key), path.Path(key), bad);
    return x;
  };
  r.from = point("from", std::nullopt);
  r.to = point("to", std::array<double, 3>{r.from.x_m, r.from.x_k, r.from.x_t});
  r.path_start = path.Number("start", 0.0, 36000.0, "s", defaults.path_start);
  r.speed_fraction = path.Number("speed_fraction", 0.0, 1.0, "(of 1/k_ff)", kDefaultSpeedFraction, true);
  if (path.Has("duration")) {
    r.path_duration = path.Number("duration", 0.0, kMaxDuration, "s", std::nullopt, true);
  } else {  // derived: checked here, naming the key it came from
    r.path_duration = PathDuration(r.from, r.to, r.speed_fraction);
    if (!(r.path_duration <= kMaxDuration)) {
      path.Fail(path.Has("speed_fraction") ? path.Get("speed_fraction") : path.node(), "path.speed_fraction",
                fmt::format("{} gives a path duration of {:g} s, more than {} s", r.speed_fraction, r.path_duration, kMaxDuration));
    }
  }
  if (top.Has("duration")) {
    r.duration = top.Number("duration", 0.0, kMaxDuration, "s", std::nullopt, true);
  } else if (r.duration = r.path_start + r.path_duration + 20.0; !(r.duration <= kMaxDuration)) {
    top.Fail(node, "duration", fmt::format("not given, and path.start + path.duration + 20 s is {:g} s, more than {} s",
                                           r.duration, kMaxDuration));
  }

  if (top.Has("impulses")) {
    const YAML::Node list = top.Get("impulses");
    if (!list.IsSequence()) top.Fail(list, "impulses", "expected a list of {time, duration, force}");
    for (size_t i = 0; i < list.size(); ++i) {
      const Map imp(list[i], fmt::format("impulses[{}]", i), where, {"time", "duration", "force"});
      Impulse p;
      p.time = imp.Number("time", 0.0, 36000.0, "s", std::nullopt);
      p.duration = imp.Number("duration", 0.0, 10.0, "s", Impulse{}.duration, true);
      p.force = imp.Number("force", -1e5, 1e5, "N", std::nullopt);
      r.impulses.push_back(p);
    }
    for (size_t i = 1; i < r.impulses.size(); ++i) {
      if (r.impulses[i].time < r.impulses[i - 1].time + r.impulses[i - 1].duration) {
        top.Fail(list[i], fmt::format("impulses[{}].time", i), "impulses must be in time order and not overlap");
      }
    }
  }

  auto& c = r.controller;
  if (top.Has("controller")) {
    const Map ctl(top.Get("controller"), "controller", where,
                  {"preset", "position_control", "static_compensation", "dynamic_compensation", "payload_adaptation",
                   "deadband_compensation", "kp", "ki", "integral_band", "integral_limit", "integral_deadzone", "kff_out", "kff_in", "k_pl",
                   "transition", "deadband_scale", "u_comp_limit", "reference_change_limit", "payload_filter",
                   "payload_quiet_band", "payload_rate", "payload_notch",
                   "frequency_identification", "dynamic_pressure_model", "integral_in_slow_motion"});
    if (ctl.Has("preset")) {  // the configuration the other keys start from
      const std::string preset = ctl.String("preset", std::nullopt);
      if (preset == "paper") c = controller::ControllerConfig::Paper();
      else if (preset == "recommended") c = controller::ControllerConfig{};
      else ctl.Fail(ctl.Get("preset"), "controller.preset", fmt::format("'{}' is not a preset (recommended, paper)", preset));
    }
    c.position_control = ctl.Bool("position_control", c.position_control);
    c.static_compensation = ctl.Bool("static_compensation", c.static_compensation);
    c.dynamic_compensation = ctl.Bool("dynamic_compensation", c.dynamic_compensation);
    c.payload_adaptation = ctl.Bool("payload_adaptation", c.payload_adaptation);
    c.deadband_compensation = ctl.Bool("deadband_compensation", c.deadband_compensation);
    c.kp = ctl.Triple("kp", 0.0, 1000.0, "1/m", c.kp);
    c.ki = ctl.Triple("ki", 0.0, 1000.0, "1/(m s)", c.ki);
    c.integral_band = ctl.Number("integral_band", 0.0, 1.0, "m", c.integral_band, true);
    c.integral_limit = ctl.Number("integral_limit", 0.0, 1.0, "", c.integral_limit);
    c.integral_deadzone = ctl.Number("integral_deadzone", 0.0, 0.01, "m", c.integral_deadzone);
    c.kff_out = ctl.Triple("kff_out", 0.0, 1000.0, "s/m", c.kff_out);
    c.kff_in = ctl.Triple("kff_in", 0.0, 1000.0, "s/m", c.kff_in);
    c.k_pl = ctl.Number("k_pl", 0.0, 1.0, "1/bar", c.k_pl);
    c.SetTransition(ctl.Number("transition", 0.0, 0.1, "", c.deadband[0].transition, true));
    c.deadband_scale = ctl.Number("deadband_scale", 0.5, 1.5, "", c.deadband_scale);
    c.u_comp_limit = ctl.Number("u_comp_limit", 0.0, 1.0, "", c.u_comp_limit);
    c.reference_change_limit = ctl.Number("reference_change_limit", 0.0, 0.5, "m", c.reference_change_limit);
    c.payload_filter_s = ctl.Number("payload_filter", 0.0, 100.0, "s", c.payload_filter_s, true);
    c.payload_quiet_band = ctl.Number("payload_quiet_band", 0.0, 1000.0, "bar", c.payload_quiet_band);
    c.payload_rate = ctl.Number("payload_rate", 0.0, 100.0, "1/s", c.payload_rate);
    c.payload_notch = ctl.Bool("payload_notch", c.payload_notch);
    c.frequency_identification = ctl.Bool("frequency_identification", c.frequency_identification);
    c.dynamic_pressure_model = ctl.Bool("dynamic_pressure_model", c.dynamic_pressure_model);
    c.integral_in_slow_motion = ctl.Bool("integral_in_slow_motion", c.integral_in_slow_motion);
  }
  if (top.Has("model_overrides")) {  // every key and its target: scenario/override_keys.h
    std::set<std::string> known;
    for (const auto& k : OverrideKeys()) known.insert(k.key);
    const Map mo(top.Get("model_overrides"), "model_overrides", where, known);
    for (const auto& k : OverrideKeys()) {
      if (!mo.Has(k.key)) continue;
      if (k.per_cylinder) {
        const auto v = mo.Triple(k.key, k.lo, k.hi, k.unit, std::nullopt);
        SetOverride(r, k, {v[0], v[1], v[2]});
      } else {
        SetOverride(r, k, {mo.Number(k.key, k.lo, k.hi, k.unit, std::nullopt, k.lo_open)});
      }
    }
  }
  if (top.Has("sensors")) {
    const Map sn(top.Get("sensors"), "sensors", where,
                 {"position_noise", "position_resolution", "position_bias", "pressure_noise", "pressure_resolution",
                  "pressure_bias", "delay", "seed"});
    auto& s = r.sensors;
    s.position_noise = sn.Number("position_noise", 0.0, 0.01, "m", s.position_noise);
    s.position_resolution = sn.Number("position_resolution", 0.0, 0.01, "m", s.position_resolution);
    s.position_bias = sn.Triple("position_bias", -0.05, 0.05, "m", s.position_bias);
    s.pressure_noise = sn.Number("pressure_noise", 0.0, 50e5, "Pa", s.pressure_noise);
    s.pressure_resolution = sn.Number("pressure_resolution", 0.0, 10e5, "Pa", s.pressure_resolution);
    // One number for every transducer, or each its own: {main_a, main_b, knuckle_a, ...} (0 if left out).
    if (sn.Has("pressure_bias") && sn.Get("pressure_bias").IsMap()) {
      const Map pb(sn.Get("pressure_bias"), "sensors.pressure_bias", where,
                   {"main_a", "main_b", "knuckle_a", "knuckle_b", "telescope_a", "telescope_b"});
      for (int i = 0; i < 3; ++i) {
        s.pressure_bias.a[i] = pb.Number(std::string(kCylinders[i]) + "_a", -50e5, 50e5, "Pa", 0.0);
        s.pressure_bias.b[i] = pb.Number(std::string(kCylinders[i]) + "_b", -50e5, 50e5, "Pa", 0.0);
      }
    } else if (sn.Has("pressure_bias")) {
      s.pressure_bias.SetAll(sn.Number("pressure_bias", -50e5, 50e5, "Pa", std::nullopt));
    }
    s.delay = sn.Number("delay", 0.0, 0.2, "s", s.delay);
    const double seed = sn.Number("seed", 0.0, 9007199254740992.0, "", static_cast<double>(s.seed));
    if (seed != std::floor(seed)) sn.Fail(sn.Get("seed"), "sensors.seed", fmt::format("{} is not a whole number", seed));
    s.seed = static_cast<std::uint64_t>(seed);
  }
  if (top.Has("verdict")) {  // how the run is judged (metrics/verdict.h)
    const Map v(top.Get("verdict"), "verdict", where, {"band", "window", "motion_from"});
    r.verdict.band = v.Number("band", 0.0, 1.0, "m", r.verdict.band, true);
    r.verdict.window = v.Number("window", 0.0, 3600.0, "s", r.verdict.window, true);
    r.verdict.motion_from = v.Number("motion_from", 0.0, 36000.0, "s", r.verdict.motion_from);
  }
  if (top.Has("deploy")) {
    const Map dep(top.Get("deploy"), "deploy", where,
                  {"start_tolerance", "tracking_error_limit", "tracking_error_cycles", "position_min", "position_max"});
    auto& ds = sc.deploy;
    // The maxima (scenario.h) keep the start check and the watchdog on: they cannot be configured away.
    ds.start_tolerance = dep.Number("start_tolerance", 0.0, DeploySafety::kMaxStartTolerance, "m", ds.start_tolerance);
    ds.tracking_error_limit =
        dep.Number("tracking_error_limit", 0.0, DeploySafety::kMaxTrackingErrorLimit, "m", ds.tracking_error_limit, true);
    const double cycles = dep.Number("tracking_error_cycles", 1.0, DeploySafety::kMaxTrackingErrorCycles, "cycles",
                                     ds.tracking_error_cycles);
    if (cycles != std::floor(cycles)) {
      dep.Fail(dep.Get("tracking_error_cycles"), "deploy.tracking_error_cycles", fmt::format("{} is not a whole number", cycles));
    }
    ds.tracking_error_cycles = static_cast<int>(cycles);
    ds.position_min = dep.Triple("position_min", 0.0, DeploySafety::kMaxPosition, "m", ds.position_min);
    ds.position_max = dep.Triple("position_max", 0.0, DeploySafety::kMaxPosition, "m", ds.position_max);
    for (int i = 0; i < 3; ++i) {
      if (!(ds.position_max[i] > ds.position_min[i])) {
        const std::string key = dep.Has("position_max") ? "position_max" : "position_min";
        dep.Fail(dep.Get(key), fmt::format("deploy.{}[{}]", key, i),
                 fmt::format("the {} range [{}, {}] m is empty: position_max must exceed position_min", kCylinders[i],
                             ds.position_min[i], ds.position_max[i]));
      }
    }
  }
  return sc;
}
}  // namespace

std::string Scenario::Weights() const { return weights_path.empty() ? DefaultWeightsPath() : weights_path; }

std::optional<controller::DeflectionEstimator> EstimatorFor(const Scenario& s, const std::string& weights) {
  if (!s.run.controller.static_compensation) return std::nullopt;
  return controller::DeflectionEstimator::Load(weights.empty() ? s.Weights() : weights);
}

Scenario LoadScenario(const std::string& path) {
  YAML::Node n;
  std::error_code ec;  // the non-throwing overload: a name too long for the OS is "cannot open", not filesystem_error
  if (!std::filesystem::is_regular_file(path, ec)) throw ScenarioError(fmt::format("{}: cannot open the scenario file", path));
  try {
    n = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ScenarioError(fmt::format("{}: cannot open the scenario file", path));
  } catch (const YAML::Exception& e) {
    throw ScenarioError(fmt::format("{}:{}: not valid YAML: {}", path, std::max(1, e.mark.line + 1), e.msg));
  }
  return ParseScenario(n, path, std::filesystem::path(path).parent_path().string());
}

}  // namespace crane::scenario
