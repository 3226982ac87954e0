// Loading the crane through MuJoCo's model-editing API (mjSpec): an MJCF file
// is parsed once; a plant is that file with a run's plugin overrides, set on a
// copy of the parsed spec and compiled. ModelCache compiles each distinct
// plant once and shares it between the cases and workers that run on it.
#pragma once

#include <mujoco/mujoco.h>

#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "plugins/attributes.h"
#include "scenario/run_spec.h"
#include "sim/model.h"

namespace crane::sim {

// Overrides travel as typed numerics named plugins::OverrideNumericName
// (plugins/attributes.h says why), set with mjs_setDouble.
using plugins::OverrideNumericName;

// One parsed MJCF file (its includes resolved at parse).
class ModelSource {
 public:
  // Throws InputError with the file's name and MuJoCo's message.
  explicit ModelSource(const std::string& path);
  ~ModelSource();
  ModelSource(const ModelSource&) = delete;
  ModelSource& operator=(const ModelSource&) = delete;

  // Throws InputError naming the file, the instance and the attribute when an
  // override names a plugin instance the file does not have, or an attribute
  // its plugin does not declare.
  void Check(const PluginOverrides& overrides) const;
  // The plant: a copy of the spec with the overrides added, compiled. Throws InputError.
  ModelPtr Compile(const PluginOverrides& overrides) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  mjSpec* spec_ = nullptr;
  mutable std::mutex mutex_;  // mj_copySpec reads spec_: one copy at a time
};

// Models this process has compiled (every ModelSource::Compile), for the
// batch's report and the tests that count them.
int ModelsCompiled();

// The compiled plants of a study, by (file, overrides): each compiled by the
// first worker that needs it, the others waiting for it, and dropped by
// Release once its last user is done (a 200-plant study keeps only the plants
// in use resident).
class ModelCache {
 public:
  using Shared = std::shared_ptr<const mjModel>;
  // The file's parse (done once, here). Throws InputError.
  const ModelSource& Source(const std::string& path);
  Shared Get(const std::string& path, const PluginOverrides& overrides);
  void Release(const std::string& path, const PluginOverrides& overrides);

 private:
  using Key = std::pair<std::string, PluginOverrides>;
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<ModelSource>> sources_;
  std::map<Key, std::shared_future<Shared>> models_;
};

}  // namespace crane::sim
