// crane_mujoco._core: the scenario loader, the lockstep runner and the controller for Python (nanobind).
// python/crane_mujoco/__init__.py wraps it: it imports mujoco and registers the plugins with
// mujoco.mj_loadPluginLibrary first, so that this module's libcrane_plugins.so and libmujoco are the ones
// already loaded (one of each in the process), and it names the package's folder as the shipped files' one.
// The runner is the one `crane run FILE.yaml` uses (apps/run_cmd.cc): studies::ScenarioExperiment and
// studies::RunExperiment, so the numbers are the CLI's to the last digit.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/array.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "controller/deflection_controller.h"
#include "core/errors.h"
#include "core/install_paths.h"
#include "renders/palette.h"
#include "scenario/scenario.h"
#include "sim/model.h"
#include "sim/plant.h"
#include "studies/experiments.h"

namespace nb = nanobind;

namespace crane::python {
namespace {

using Array = nb::ndarray<nb::numpy, double, nb::ndim<1>>;

// A NumPy array that owns the vector's data (no copy).
Array ToArray(std::vector<double> v) {
  auto* owned = new std::vector<double>(std::move(v));
  nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<std::vector<double>*>(p); });
  return Array(owned->data(), {owned->size()}, owner);
}

// The raw structs behind mujoco.MjModel / mujoco.MjData (their `_address`): the same libmujoco, so the same layout.
mjModel* ModelAt(std::uintptr_t address) { return reinterpret_cast<mjModel*>(address); }
mjData* DataAt(std::uintptr_t address) { return reinterpret_cast<mjData*>(address); }

// One run's traces at 100 Hz: every column of its CSV under the CSV's name (studies::TraceColumns), the
// unrounded numbers the CSV prints, and the bandpass centre the CSV does not have.
nb::dict Traces(studies::RunResult& r) {
  nb::dict t;
  const auto& columns = studies::TraceColumns();
  for (size_t i = 0; i < columns.size() && i < r.columns.size(); ++i)
    t[columns[i].name] = ToArray(std::move(r.columns[i]));
  t["omega_f_rad_s"] = ToArray(std::move(r.omega_f));
  return t;
}

// A scenario file's run against its references, as `crane run FILE.yaml` runs it: the summary as JSON text
// (nlohmann's shortest round-trip form, so json.loads gives the same doubles) and each run's traces.
std::pair<std::string, nb::dict> Run(const std::string& file, const std::string& out_dir, int jobs) {
  studies::ExperimentOptions e = studies::ScenarioExperiment(file, out_dir);
  e.jobs = jobs;
  studies::ExperimentReport report;
  {
    nb::gil_scoped_release unlocked;  // the runs take seconds, on threads of their own
    report = studies::RunExperiment(e);
  }
  nb::dict traces;
  for (auto& r : report.runs) {
    const std::string name = r.name;
    traces[name.c_str()] = Traces(r);
  }
  return {report.summary.dump(), traces};
}

// A scenario file, read and validated as every run reads it.
struct Scenario {
  scenario::Scenario s;
  std::string file;
};

std::array<double, 3> Triple(const kinematics::CylinderPositions& x) { return {x.x_m, x.x_k, x.x_t}; }

// The controller of a scenario (its gains, blocks and estimator weights) on its own nominal crane, for a loop of
// the caller's: start() plans the scenario's path from the measured pose, step() is one 10 ms step.
class Controller {
 public:
  explicit Controller(const Scenario& sc, const std::string& weights)
      : spec_(sc.s.run), estimator_(scenario::EstimatorFor(sc.s, weights)),
        ctrl_(std::make_unique<controller::DeflectionController>(spec_.controller,
                                                                 estimator_ ? &*estimator_ : nullptr)) {}

  void Start(const std::array<double, 3>& measured) {
    ctrl_->Reset();
    ctrl_->SetPath(scenario::PathFromMeasured(spec_, measured));
  }

  nb::dict Step(double time, const std::array<double, 3>& position, const std::array<double, 3>& p_a,
                const std::array<double, 3>& p_b) {
    controller::CraneState state;
    state.time = time;
    state.position = position;
    state.p_a = p_a;
    state.p_b = p_b;
    const controller::ControllerOutput& o = ctrl_->Step(state);
    nb::dict d;
    d["u"] = o.command.u;  // the valve commands in [-1, 1]: main, knuckle, telescope
    d["reference"] = o.reference;
    d["modified_reference"] = o.modified_reference;
    d["u_ff"] = o.u_ff;
    d["u_fb"] = o.u_fb;
    d["u_comp"] = o.u_comp;
    d["omega_f"] = o.omega_f;
    d["payload_kg"] = o.payload_kg;
    return d;
  }

  double period() const { return controller::kControlPeriod; }

 private:
  scenario::RunSpec spec_;
  std::optional<controller::DeflectionEstimator> estimator_;  // outlives ctrl_, which points at it
  std::unique_ptr<controller::DeflectionController> ctrl_;
};

}  // namespace
}  // namespace crane::python

NB_MODULE(_core, m) {
  using namespace crane::python;
  namespace core = crane::core;
  m.doc() = "The crane's scenario loader, lockstep runner and controller (use the crane_mujoco package)";
  // The project's errors as Python exceptions with its message (file, line, key).
  nb::exception<crane::InputError>(m, "InputError", PyExc_ValueError);
  nb::exception<crane::IoError>(m, "IoError", PyExc_OSError);

  m.def("set_share_dir", [](const std::string& dir) { core::SetShareDir(dir); }, nb::arg("dir"),
        "Where the shipped mjcf/, data/, scenarios/ and sweeps/ are (the package's folder).");
  m.def("share_dir", &core::ShareDir);
  m.def("mujoco_version", [] { return std::string(mj_versionString()); }, "The linked libmujoco's version.");
  // The one palette (renders/palette.h, compiled into this module: no renderer), for plots of one's own.
  m.def("palette", [] {
    nb::dict d;
    for (auto p :
         {crane::renders::Part::kUnloaded, crane::renders::Part::kUncompensated, crane::renders::Part::kCompensated})
      d[crane::renders::PartName(p)] = crane::renders::PartColour(p).Hex();
    return d;
  }, "Each run's part and its colour, as in the video and every PNG: {\"unloaded\": \"#21b040\", ...}.");
  m.def(
      "part_of",
      [](double payload_kg, bool static_compensation, bool dynamic_compensation) {
        return std::string(
            crane::renders::PartName(crane::renders::PartOf(payload_kg, static_compensation, dynamic_compensation)));
      },
      nb::arg("payload_kg"), nb::arg("static_compensation"), nb::arg("dynamic_compensation"),
      "A run's part from its payload and compensators: unloaded, uncompensated or compensated.");
  m.def("trace_columns", [] {
    std::vector<std::string> names;
    for (const auto& c : crane::studies::TraceColumns()) names.emplace_back(c.name);
    return names;
  }, "The CSV's columns, in its order: the keys of each run's traces (with omega_f_rad_s).");
  m.def("run", &Run, nb::arg("file"), nb::arg("out_dir") = "", nb::arg("jobs") = 0,
        "Runs a scenario file with its reference runs: (summary as JSON text, {run: {column: array}}).");

  nb::class_<Scenario>(m, "Scenario")
      .def(
          "__init__",
          [](Scenario* self, const std::string& file) {
            new (self) Scenario{crane::scenario::LoadScenario(file), file};
          },
          nb::arg("file"))
      .def_prop_ro("file", [](const Scenario& s) { return s.file; })
      .def_prop_ro("name", [](const Scenario& s) { return s.s.run.name; })
      .def_prop_ro("payload_kg", [](const Scenario& s) { return s.s.run.payload_kg; })
      .def_prop_ro("duration_s", [](const Scenario& s) { return s.s.run.duration; })
      .def_prop_ro("path_from", [](const Scenario& s) { return Triple(s.s.run.from); })
      .def_prop_ro("path_to", [](const Scenario& s) { return Triple(s.s.run.to); })
      .def_prop_ro("model_path", [](const Scenario& s) { return s.s.model_path; })
      .def_prop_ro("weights_path", [](const Scenario& s) { return s.s.Weights(); })
      .def(
          "yaml", [](const Scenario& s) { return crane::scenario::ScenarioYaml(s.s); },
          "The resolved scenario, every key with its value.");

  m.def(
      "prepare_plant",
      [](std::uintptr_t model, std::uintptr_t data, const Scenario& sc) {
        mjModel* mm = ModelAt(model);
        const crane::sim::CraneModel crane(mm);
        return crane::sim::PreparePlant(mm, DataAt(data), crane, sc.s.run);
      },
      nb::arg("model_address"), nb::arg("data_address"), nb::arg("scenario"),
      "sim::PreparePlant on a mujoco model and data: the scenario's payload and model overrides, the crane at rest "
      "at the path's start held by its hydraulics, time 0; returns the unloaded static tip z at the path's end [m].");
  m.def(
      "tip",
      [](std::uintptr_t model, std::uintptr_t data) {
        const crane::sim::CraneModel crane(ModelAt(model));
        const auto t = crane.Tip(DataAt(data));
        return std::make_tuple(t.x, t.z);
      },
      nb::arg("model_address"), nb::arg("data_address"), "The tip (the laser tracker's reflector) x, z [m].");

  nb::class_<Controller>(m, "Controller")
      .def(nb::init<const Scenario&, const std::string&>(), nb::arg("scenario"), nb::arg("weights") = "")
      .def("start", &Controller::Start, nb::arg("measured"))
      .def("step", &Controller::Step, nb::arg("time"), nb::arg("position"), nb::arg("p_a"), nb::arg("p_b"))
      .def_prop_ro("period", &Controller::period);
}
