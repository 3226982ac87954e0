#include "scenario/keys.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "controller/kinematics/nominal.h"

namespace crane::scenario {

namespace {

constexpr const char* kCylinders[3] = {"main", "knuckle", "telescope"};

// A key without its target yet.
Key Row(std::string path, Kind kind, double lo, double hi, bool lo_open, std::string unit) {
  Key k;
  k.path = std::move(path), k.kind = kind, k.lo = lo, k.hi = hi, k.lo_open = lo_open, k.unit = std::move(unit);
  return k;
}

// A key on a field `ref(scenario)` of type T, written back as it is.
template <class T, class Ref>
Key On(std::string path, Kind kind, double lo, double hi, std::string unit, Ref ref, bool lo_open = false) {
  Key k = Row(std::move(path), kind, lo, hi, lo_open, std::move(unit));
  k.set = [ref](Scenario& s, const Value& v) { ref(s) = std::get<T>(v); };
  k.get = [ref](const Scenario& s) { return std::optional<Value>(ref(const_cast<Scenario&>(s))); };
  return k;
}
template <class Ref>
Key Number(std::string path, double lo, double hi, std::string unit, Ref ref, bool lo_open = false) {
  return On<double>(std::move(path), Kind::kNumber, lo, hi, std::move(unit), ref, lo_open);
}
template <class Ref>
Key Flag(std::string path, Ref ref) {
  return On<bool>(std::move(path), Kind::kBool, 0, 0, "", ref);
}
template <class Ref>
Key Three(std::string path, double lo, double hi, std::string unit, Ref ref) {
  return On<Triple>(std::move(path), Kind::kTriple, lo, hi, std::move(unit), ref);
}
// A whole number kept in an integer field.
template <class Ref>
Key Whole(std::string path, double lo, double hi, std::string unit, Ref ref) {
  Key k = Row(std::move(path), Kind::kWhole, lo, hi, false, std::move(unit));
  k.set = [ref](Scenario& s, const Value& v) {
    auto& field = ref(s);
    field = static_cast<std::remove_reference_t<decltype(field)>>(std::get<double>(v));
  };
  k.get = [ref](const Scenario& s) {
    return std::optional<Value>(static_cast<double>(ref(const_cast<Scenario&>(s))));
  };
  return k;
}

// A path's end: within the nominal crane's strokes (the controller plans on it).
Key Point(std::string path, kinematics::CylinderPositions RunSpec::*end) {
  Key k = Row(path, Kind::kTriple, -100.0, 100.0, false, "m");
  k.set = [end](Scenario& s, const Value& v) {
    const auto& t = std::get<Triple>(v);
    s.run.*end = {t[0], t[1], t[2]};
  };
  k.get = [end](const Scenario& s) {
    const auto& x = s.run.*end;
    return std::optional<Value>(Triple{x.x_m, x.x_k, x.x_t});
  };
  k.check = [path](const Value& v) {
    const auto& t = std::get<Triple>(v);
    const std::string bad = kinematics::CheckStroke(controller::NominalGeometry(), {t[0], t[1], t[2]});
    if (!bad.empty()) throw KeyFault{path, bad};
  };
  return k;
}

// A plant override: a field of the compiled model (ModelOverrides), or a plugin attribute on
// named instances, compiled into the plant (sim::ModelSource). Per cylinder: instance i takes
// number i of a triple.
Key ModelField(const char* name, double lo, double hi, std::string unit, std::optional<double> ModelOverrides::*field,
               bool lo_open = false) {
  Key k = Row(std::string("model_overrides.") + name, Kind::kNumber, lo, hi, lo_open, std::move(unit));
  k.set = [field](Scenario& s, const Value& v) { s.run.overrides.*field = std::get<double>(v); };
  k.get = [field](const Scenario& s) {
    const auto& x = s.run.overrides.*field;
    return x ? std::optional<Value>(*x) : std::nullopt;
  };
  return k;
}
Key PluginAttribute(const char* name, double lo, double hi, std::string unit, std::vector<std::string> instances,
                    std::string attribute, bool per_cylinder = false) {
  Key k = Row(std::string("model_overrides.") + name, per_cylinder ? Kind::kTriple : Kind::kNumber, lo, hi, false,
              std::move(unit));
  k.set = [=](Scenario& s, const Value& v) {
    for (size_t i = 0; i < instances.size(); ++i) {
      s.run.plugin_overrides[instances[i]][attribute] = per_cylinder ? std::get<Triple>(v)[i] : std::get<double>(v);
    }
  };
  k.get = [=](const Scenario& s) -> std::optional<Value> {
    Triple t{};
    for (size_t i = 0; i < (per_cylinder ? instances.size() : 1); ++i) {
      const auto inst = s.run.plugin_overrides.find(instances[i]);
      if (inst == s.run.plugin_overrides.end()) return std::nullopt;
      const auto a = inst->second.find(attribute);
      if (a == inst->second.end()) return std::nullopt;
      t[i] = a->second;
    }
    return per_cylinder ? Value(t) : Value(t[0]);
  };
  return k;
}

std::vector<Key> MakeKeys() {
  using S = Scenario;
  std::vector<Key> keys;
  auto add = [&](Key k) { keys.push_back(std::move(k)); };
  Key name = On<std::string>("name", Kind::kText, 0, 0, "", [](S& s) -> std::string& { return s.run.name; });
  name.check = [](const Value& v) {
    const auto& n = std::get<std::string>(v);
    if (n.empty() || n.find_first_of("/\\ ") != std::string::npos) {
      throw KeyFault{"name", fmt::format("'{}' must be a non-empty word (no spaces or slashes)", n)};
    }
  };
  add(name);
  add(Number(
      "duration", 0.0, kMaxDuration, "s", [](S& s) -> double& { return s.run.duration; }, true));
  add(Number("payload", 0.0, 5000.0, "kg", [](S& s) -> double& { return s.run.payload_kg; }));
  // The model and the weights as written ("default": the shipped ones); Resolve makes them paths.
  for (auto [key, member] : {std::pair{"model", &S::model_path}, std::pair{"weights", &S::weights_path}}) {
    Key k = On<std::string>(key, Kind::kText, 0, 0, "", [member = member](S& s) -> std::string& { return s.*member; });
    k.get = [member = member](const S& s) {
      return std::optional<Value>((s.*member).empty() ? "default" : s.*member);
    };
    add(k);
  }
  add(Point("path.from", &RunSpec::from));
  add(Point("path.to", &RunSpec::to));
  add(Number("path.start", 0.0, 36000.0, "s", [](S& s) -> double& { return s.run.path_start; }));
  add(Number(
      "path.duration", 0.0, kMaxDuration, "s", [](S& s) -> double& { return s.run.path_duration; }, true));
  add(Number(
      "path.speed_fraction", 0.0, 1.0, "(of 1/k_ff)", [](S& s) -> double& { return s.run.speed_fraction; }, true));
  add(On<std::vector<Impulse>>("impulses", Kind::kImpulses, 0, 0, "",
                               [](S& s) -> std::vector<Impulse>& { return s.run.impulses; }));

  // The controller: a preset first, the configuration the other keys start from.
  Key preset = Row("controller.preset", Kind::kText, 0, 0, false, "");
  preset.set = [](S& s, const Value& v) {
    s.run.controller =
        std::get<std::string>(v) == "paper" ? controller::ControllerConfig::Paper() : controller::ControllerConfig{};
  };
  preset.get = [](const S&) { return std::optional<Value>(); };  // written as the keys it sets
  preset.check = [](const Value& v) {
    const auto& p = std::get<std::string>(v);
    if (p != "paper" && p != "recommended")
      throw KeyFault{"controller.preset", fmt::format("'{}' is not a preset (recommended, paper)", p)};
  };
  add(preset);
#define CTL(field) \
  [](S & s) -> auto& { return s.run.controller.field; }
  add(Flag("controller.position_control", CTL(position_control)));
  add(Flag("controller.static_compensation", CTL(static_compensation)));
  add(Flag("controller.dynamic_compensation", CTL(dynamic_compensation)));
  add(Flag("controller.payload_adaptation", CTL(payload_adaptation)));
  add(Flag("controller.deadband_compensation", CTL(deadband_compensation)));
  add(Three("controller.kp", 0.0, 1000.0, "1/m", CTL(kp)));
  add(Three("controller.ki", 0.0, 1000.0, "1/(m s)", CTL(ki)));
  add(Number("controller.integral_band", 0.0, 1.0, "m", CTL(integral_band), true));
  add(Number("controller.integral_limit", 0.0, 1.0, "", CTL(integral_limit)));
  add(Number("controller.integral_deadzone", 0.0, 0.01, "m", CTL(integral_deadzone)));
  add(Number("controller.integral_preload", 0.0, 1.0, "", CTL(integral_preload)));
  add(Three("controller.integral_settle_time", 0.0, 1000.0, "s", CTL(integral_settle_time)));
  add(Number("controller.integral_settle_window", 0.0, 1000.0, "s", CTL(integral_settle_window)));
  add(Three("controller.kff_out", 0.0, 1000.0, "s/m", CTL(kff_out)));
  add(Three("controller.kff_in", 0.0, 1000.0, "s/m", CTL(kff_in)));
  add(Number("controller.k_pl", 0.0, 1.0, "1/bar", CTL(k_pl)));
  Key transition = Number("controller.transition", 0.0, 0.1, "", CTL(deadband[0].transition), true);
  transition.set = [](S& s, const Value& v) { s.run.controller.SetTransition(std::get<double>(v)); };  // every valve's
  add(transition);
  add(Number("controller.deadband_scale", 0.5, 1.5, "", CTL(deadband_scale)));
  add(Three("controller.deadband_adaptation_rate", 0.0, 1000.0, "1/(m s)", CTL(deadband_adaptation_rate)));
  add(Three("controller.deadband_fade_in_rate", 0.0, 1000.0, "1/(m s)", CTL(deadband_fade_in_rate)));
  add(Number("controller.deadband_fade_in_from", 0.0, 1.0, "", CTL(deadband_fade_in_from)));
  add(Number("controller.deadband_adaptation_limit", 0.0, 0.9, "", CTL(deadband_adaptation_limit)));
  add(Number("controller.deadband_adaptation_deadzone", 0.0, 0.01, "m", CTL(deadband_adaptation_deadzone)));
  add(Number("controller.u_comp_limit", 0.0, 1.0, "", CTL(u_comp_limit)));
  add(Number("controller.reference_change_limit", 0.0, 0.5, "m", CTL(reference_change_limit)));
  add(Number("controller.payload_filter", 0.0, 100.0, "s", CTL(payload_filter_s), true));
  add(Number("controller.payload_quiet_band", 0.0, 1000.0, "bar", CTL(payload_quiet_band)));
  add(Number("controller.payload_rate", 0.0, 100.0, "1/s", CTL(payload_rate)));
  add(Flag("controller.payload_notch", CTL(payload_notch)));
  add(Flag("controller.frequency_identification", CTL(frequency_identification)));
  add(Flag("controller.dynamic_pressure_model", CTL(dynamic_pressure_model)));
  add(Flag("controller.dynamic_acceleration_model", CTL(dynamic_acceleration_model)));
  add(Flag("controller.integral_in_slow_motion", CTL(integral_in_slow_motion)));
  add(Flag("controller.compression_feedforward", CTL(compression.enabled)));
  add(Number("controller.compression_bulk_modulus", 1e7, 1e10, "Pa", CTL(compression.bulk_modulus), true));
  add(Flag("controller.stiffness_adaptation", CTL(stiffness.enabled)));
  add(Number("controller.stiffness_window", 0.0, 600.0, "s", CTL(stiffness.window_s), true));
  add(Number("controller.stiffness_pulse", -1.0, 1.0, "", CTL(stiffness.pulse)));
  add(Number("controller.stiffness_reference_ratio", 0.5, 2.0, "", CTL(stiffness.reference_ratio), true));
  add(Number("controller.stiffness_structure_mass", 0.0, 1e5, "kg", CTL(stiffness.structure_mass_kg)));
  add(Number("controller.stiffness_static_share", 0.0, 1.0, "", CTL(stiffness.static_share), true));
#undef CTL

  // The plant: a field of the compiled model set on the run's own copy (no compile), or a plugin
  // attribute compiled into the plant (sim::ModelSource).
  add(ModelField("flex_stiffness", 0.0, 1e9, "N m/rad", &ModelOverrides::flex_stiffness, true));
  add(ModelField("flex_damping", 0.0, 1e8, "N m s/rad", &ModelOverrides::flex_damping));
  // Coulomb friction of each stage (the joints' frictionloss).
  add(ModelField("telescope_friction", 0.0, 1e6, "N", &ModelOverrides::telescope_friction));
  add(PluginAttribute("bulk_modulus", 1e7, 5e9, "Pa", {"main", "knuckle", "telescope"}, "bulk_liquid"));
  add(PluginAttribute("valve_flow", 1e-6, 1.0, "m^3/s", {"main", "knuckle", "telescope"}, "rated_flow", true));
  // The plant's deadbands over the MJCF's (Table 6); the controller keeps inverting Table 6's.
  add(PluginAttribute("deadband_scale", 0.0, 2.5, "", {"main", "knuckle", "telescope"}, "deadband_scale"));
  // The main and knuckle cylinders' Coulomb friction (the stages' is telescope_friction).
  add(PluginAttribute("cylinder_friction", 0.0, 1e5, "N", {"main", "knuckle"}, "coulomb"));

#define SEN(field) \
  [](S & s) -> auto& { return s.run.sensors.field; }
  add(Number("sensors.position_noise", 0.0, 0.01, "m", SEN(position_noise)));
  add(Number("sensors.position_resolution", 0.0, 0.01, "m", SEN(position_resolution)));
  add(Three("sensors.position_bias", -0.05, 0.05, "m", SEN(position_bias)));
  add(Number("sensors.pressure_noise", 0.0, 50e5, "Pa", SEN(pressure_noise)));
  add(Number("sensors.pressure_resolution", 0.0, 10e5, "Pa", SEN(pressure_resolution)));
  // One number for every transducer, or each its own (sensors.pressure_bias.main_a, ...).
  Key all = Number("sensors.pressure_bias", -50e5, 50e5, "Pa", SEN(pressure_noise));
  all.set = [](S& s, const Value& v) { s.run.sensors.pressure_bias.SetAll(std::get<double>(v)); };
  all.get = [](const S&) { return std::optional<Value>(); };  // written as the six
  add(all);
  for (int i = 0; i < 3; ++i) {
    add(Number(fmt::format("sensors.pressure_bias.{}_a", kCylinders[i]), -50e5, 50e5, "Pa",
               [i](S& s) -> double& { return s.run.sensors.pressure_bias.a[i]; }));
    add(Number(fmt::format("sensors.pressure_bias.{}_b", kCylinders[i]), -50e5, 50e5, "Pa",
               [i](S& s) -> double& { return s.run.sensors.pressure_bias.b[i]; }));
  }
  add(Number("sensors.delay", 0.0, 0.2, "s", SEN(delay)));
  add(Whole("sensors.seed", 0.0, 9007199254740992.0, "", SEN(seed)));
#undef SEN

  add(Number(
      "verdict.band", 0.0, 1.0, "m", [](S& s) -> double& { return s.run.verdict.band; }, true));
  add(Number(
      "verdict.window", 0.0, 3600.0, "s", [](S& s) -> double& { return s.run.verdict.window; }, true));
  add(Number("verdict.motion_from", 0.0, 36000.0, "s", [](S& s) -> double& { return s.run.verdict.motion_from; }));
  // The maxima (scenario.h) keep the start check and the watchdog on: they cannot be configured away.
  add(Number("deploy.start_tolerance", 0.0, DeploySafety::kMaxStartTolerance, "m",
             [](S& s) -> double& { return s.deploy.start_tolerance; }));
  add(Number(
      "deploy.tracking_error_limit", 0.0, DeploySafety::kMaxTrackingErrorLimit, "m",
      [](S& s) -> double& { return s.deploy.tracking_error_limit; }, true));
  add(Whole("deploy.tracking_error_cycles", 1.0, DeploySafety::kMaxTrackingErrorCycles, "cycles",
            [](S& s) -> int& { return s.deploy.tracking_error_cycles; }));
  // The CAN layer's plausible readings (backends/can/can_crane.h); min < max is checked by Resolve.
  add(Three("deploy.position_min", 0.0, DeploySafety::kMaxPosition, "m",
            [](S& s) -> Triple& { return s.deploy.position_min; }));
  add(Three("deploy.position_max", 0.0, DeploySafety::kMaxPosition, "m",
            [](S& s) -> Triple& { return s.deploy.position_max; }));

  // The estimator calibrated on this crane (scenario.h, Calibration): written only when it is on.
  auto when_on = [](Key k) {
    k.get = [get = k.get](const S& s) { return s.calibration.On() ? get(s) : std::optional<Value>(); };
    return k;
  };
  Key campaign = when_on(On<std::string>("calibration.campaign", Kind::kText, 0, 0, "",
                                         [](S& s) -> std::string& { return s.calibration.campaign; }));
  campaign.check = [](const Value& v) {
    const auto& c = std::get<std::string>(v);
    if (c != "none" && c != "realistic" && c != "noise-free")
      throw KeyFault{"calibration.campaign", fmt::format("'{}' is not a campaign (none, realistic, noise-free)", c)};
  };
  add(campaign);
  add(when_on(Whole("calibration.points", 20.0, Calibration::kMaxPoints, "poses",
                    [](S& s) -> int& { return s.calibration.points; })));
  add(when_on(Number(
      "calibration.settle_s", 0.0, 600.0, "s", [](S& s) -> double& { return s.calibration.settle_s; }, true)));
  add(when_on(Number("calibration.read_s", 0.0, 60.0, "s", [](S& s) -> double& { return s.calibration.read_s; })));
  return keys;
}

void CheckNumber(const Key& k, const std::string& key, double d, int element = -1) {
  if (d < k.lo || d > k.hi || (k.lo_open && d == k.lo)) {
    throw KeyFault{key,
                   fmt::format("{} is outside {}{}, {}]{}{}", d, k.lo_open ? "(" : "[", k.lo, k.hi,
                               k.unit.empty() ? "" : " ", k.unit),
                   element};
  }
  if (k.kind == Kind::kWhole && d != std::floor(d))
    throw KeyFault{key, fmt::format("{} is not a whole number", d), element};
}

// An impulse's fields: {time, duration, force}, in time order and not overlapping.
void CheckImpulses(const std::vector<Impulse>& list) {
  for (size_t i = 0; i < list.size(); ++i) {
    const auto& p = list[i];
    auto in = [&](const char* field, double v, double lo, double hi, bool lo_open, const char* unit) {
      if (v < lo || v > hi || (lo_open && v == lo)) {
        throw KeyFault{fmt::format("impulses[{}].{}", i, field),
                       fmt::format("{} is outside {}{}, {}] {}", v, lo_open ? "(" : "[", lo, hi, unit),
                       static_cast<int>(i)};
      }
    };
    in("time", p.time, 0.0, 36000.0, false, "s");
    in("duration", p.duration, 0.0, 10.0, true, "s");
    in("force", p.force, -1e5, 1e5, false, "N");
    if (i > 0 && p.time < list[i - 1].time + list[i - 1].duration) {
      throw KeyFault{fmt::format("impulses[{}].time", i), "impulses must be in time order and not overlap",
                     static_cast<int>(i)};
    }
  }
}

}  // namespace

const std::vector<Key>& Keys() {
  static const std::vector<Key> keys = MakeKeys();
  return keys;
}

const Key* FindKey(const std::string& path) {
  for (const auto& k : Keys()) {
    if (k.path == path) return &k;
  }
  return nullptr;
}

std::vector<std::string> KeysIn(const std::string& section) {
  const std::string prefix = section.empty() ? "" : section + ".";
  std::set<std::string> names;
  for (const auto& k : Keys()) {
    if (k.path.rfind(prefix, 0) != 0) continue;
    const std::string rest = k.path.substr(prefix.size());
    names.insert(rest.substr(0, rest.find('.')));
  }
  return {names.begin(), names.end()};
}

bool IsSection(const std::string& path) {
  for (const auto& k : Keys()) {
    if (k.path.rfind(path + ".", 0) == 0) return true;
  }
  return false;
}

void Check(const Key& k, const Value& v) {
  switch (k.kind) {
    case Kind::kNumber:
    case Kind::kWhole:
      if (!std::holds_alternative<double>(v))
        throw KeyFault{k.path, fmt::format("expected a number, found '{}'", Text(v))};
      CheckNumber(k, k.path, std::get<double>(v));
      break;
    case Kind::kBool:
      if (!std::holds_alternative<bool>(v))
        throw KeyFault{k.path, fmt::format("expected true or false, found '{}'", Text(v))};
      break;
    case Kind::kText:
      if (!std::holds_alternative<std::string>(v)) throw KeyFault{k.path, "expected a string"};
      break;
    case Kind::kTriple:
      if (!std::holds_alternative<Triple>(v))
        throw KeyFault{k.path, "expected a list of 3 numbers [main, knuckle, telescope]"};
      for (int i = 0; i < 3; ++i) CheckNumber(k, fmt::format("{}[{}]", k.path, i), std::get<Triple>(v)[i], i);
      break;
    case Kind::kImpulses:
      if (!std::holds_alternative<std::vector<Impulse>>(v))
        throw KeyFault{k.path, "expected a list of {time, duration, force}"};
      CheckImpulses(std::get<std::vector<Impulse>>(v));
      break;
  }
  if (k.check) k.check(v);
}

std::string Text(const Value& v) {
  struct {
    std::string operator()(double d) const { return fmt::format("{}", d); }  // shortest round trip
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(const Triple& t) const { return fmt::format("[{}, {}, {}]", t[0], t[1], t[2]); }
    std::string operator()(const std::vector<Impulse>& list) const {
      std::string out;
      for (const auto& p : list) {
        out += fmt::format("{}{{time: {}, duration: {}, force: {}}}", out.empty() ? "" : ", ", p.time, p.duration,
                           p.force);
      }
      return "[" + out + "]";
    }
  } text;
  return std::visit(text, v);
}

void ApplyOverride(RunSpec& run, const std::string& name, const std::vector<double>& values) {
  const std::string path = "model_overrides." + name;
  const Key* k = FindKey(path);
  if (!k) {
    std::string known;
    for (const auto& n : KeysIn("model_overrides")) known += (known.empty() ? "" : ", ") + n;
    throw InputError(fmt::format("{}: unknown key (known here: {})", path, known), path);
  }
  const size_t n = k->kind == Kind::kTriple ? 3 : 1;
  if (values.size() != n)
    throw InputError(fmt::format("{}: expected {} number(s), found {}", path, n, values.size()), path);
  const Value v = n == 3 ? Value(Triple{values[0], values[1], values[2]}) : Value(values[0]);
  try {
    Check(*k, v);
  } catch (const KeyFault& f) {
    throw InputError(f.key + ": " + f.reason, f.key);
  }
  Scenario s;
  s.run = std::move(run);
  k->set(s, v);
  run = std::move(s.run);
}

}  // namespace crane::scenario
