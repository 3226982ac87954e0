#include "sim/model_source.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <fmt/format.h>

#include "plugins/hydraulic_plugins.h"

namespace crane::sim {
namespace {

std::atomic<int> compiled{0};

// The plugin instance named `name` in the spec (an <instance> of <extension>), or null.
mjsPlugin* FindInstance(const mjSpec* s, const std::string& name) {
  for (mjsElement* e = mjs_firstElement(s, mjOBJ_PLUGIN); e; e = mjs_nextElement(s, e)) {
    mjsPlugin* p = mjs_asPlugin(e);
    if (p && name == mjs_getString(p->name)) return p;
  }
  return nullptr;
}

}  // namespace

int ModelsCompiled() { return compiled.load(); }

ModelSource::ModelSource(const std::string& path) : path_(path) {
  plugins::RegisterHydraulicPlugins();  // the parser checks the plugins' names
  char error[1024] = "";
  spec_ = mj_parseXML(path.c_str(), nullptr, error, sizeof(error));
  if (!spec_) throw InputError(fmt::format("{}: cannot load the model: {}", path, error));
}

ModelSource::~ModelSource() { mj_deleteSpec(spec_); }

void ModelSource::Check(const PluginOverrides& overrides) const {
  for (const auto& [instance, attributes] : overrides) {
    const mjsPlugin* p = FindInstance(spec_, instance);
    if (!p) throw InputError(fmt::format("{}: no plugin instance '{}' to override", path_, instance));
    const mjpPlugin* plugin = mjp_getPlugin(mjs_getString(p->plugin_name), nullptr);
    for (const auto& [attribute, value] : attributes) {
      const bool known = plugin && std::any_of(plugin->attributes, plugin->attributes + plugin->nattribute,
                                               [&](const char* a) { return attribute == a; });
      if (!known) {
        throw InputError(fmt::format("{}: plugin instance '{}' has no attribute '{}' to override", path_, instance,
                                     attribute));
      }
    }
  }
}

ModelPtr ModelSource::Compile(const PluginOverrides& overrides) const {
  Check(overrides);
  mjSpec* s = nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s = mj_copySpec(spec_);
  }
  if (!s) throw InputError(fmt::format("{}: cannot copy the parsed model", path_));
  for (const auto& [instance, attributes] : overrides) {
    for (const auto& [attribute, value] : attributes) {
      mjsNumeric* n = mjs_addNumeric(s);
      mjs_setName(n->element, OverrideNumericName(instance, attribute).c_str());
      mjs_setDouble(n->data, &value, 1);
      n->size = 1;
    }
  }
  mjModel* m = mj_compile(s, nullptr);
  const std::string error = m ? "" : mjs_getError(s);
  mj_deleteSpec(s);
  if (!m)
    throw InputError(
        fmt::format("{}{}: cannot load the model: {}", path_, overrides.empty() ? "" : " (with overrides)", error));
  ++compiled;
  return ModelPtr(m);
}

const ModelSource& ModelCache::Source(const std::string& path) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& s = sources_[path];
  if (!s) s = std::make_unique<ModelSource>(path);
  return *s;
}

ModelCache::Shared ModelCache::Get(const std::string& path, const PluginOverrides& overrides) {
  const ModelSource& source = Source(path);
  std::promise<Shared> mine;
  std::shared_future<Shared> f;
  bool compile = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto [it, added] = models_.try_emplace(Key{path, overrides});
    if (added) it->second = mine.get_future().share();
    f = it->second;
    compile = added;
  }
  if (compile) {
    try {
      mine.set_value(Shared(source.Compile(overrides).release(), ModelDeleter{}));
    } catch (...) {
      mine.set_exception(std::current_exception());  // the waiting workers get the same error
    }
  }
  return f.get();
}

void ModelCache::Release(const std::string& path, const PluginOverrides& overrides) {
  std::lock_guard<std::mutex> lock(mutex_);
  models_.erase(Key{path, overrides});
}

}  // namespace crane::sim
