#include "controller/estimator/estimator.h"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.h"

namespace crane::controller {

Forward Propagate(const Network& n, const Eigen::Vector3d& x) {
  Forward f;
  f.s_x = ((x - n.x_min).array() * 2.0 / (n.x_max - n.x_min).array() - 1.0).matrix();  // eq. 30, [-1, 1]
  f.h = (n.w_h * f.s_x + n.b_h).array().tanh().matrix();                                 // eq. 35-36
  f.y = (n.w_y * f.h + n.b_y).array().tanh().matrix();                                   // eq. 37-38
  f.s_y = ((f.y.array() + 1.0) * 0.5 * (n.y_max - n.y_min).array() + n.y_min.array()).matrix();  // eq. 39
  return f;
}

DeflectionEstimator::DeflectionEstimator(std::vector<Network> members, TrainingInfo info,
                                         std::optional<PayloadModel> payload)
    : members_(std::move(members)), info_(std::move(info)), payload_(std::move(payload)) {
  if (members_.empty() || members_.size() > static_cast<size_t>(kMaxMembers)) {
    throw std::invalid_argument(fmt::format("an estimator has 1 to {} members, not {}", kMaxMembers, members_.size()));
  }
  for (const Network& n : members_) {
    if (n.x_min != members_[0].x_min || n.x_max != members_[0].x_max || n.y_min != members_[0].y_min ||
        n.y_max != members_[0].y_max) {
      throw std::invalid_argument("an estimator's members share one scaling (eq. 31-32, 42-43)");
    }
  }
}

Eigen::Matrix<double, PayloadModel::kTerms, 1> PayloadModel::Basis(const Eigen::Vector3d& u) {
  Eigen::Matrix<double, kTerms, 1> b;
  int k = 0;
  b(k++) = 1.0;
  for (int i = 0; i < 3; ++i) b(k++) = u(i);
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) b(k++) = u(i) * u(j);
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j)
      for (int l = j; l < 3; ++l) b(k++) = u(i) * u(j) * u(l);
  return b;
}

Eigen::Vector3d PayloadModel::Scale(const Eigen::Vector3d& x) const {
  return ((x - x_min).array() * 2.0 / (x_max - x_min).array() - 1.0).matrix();
}

double PayloadModel::Payload(const Eigen::Vector3d& x, double p_load_bar) const {
  const auto b = Basis(Scale(x));
  const double p0 = unloaded.dot(b), p1 = loaded.dot(b);
  return payload_kg * (p_load_bar - p0) / (p1 - p0);
}

double PayloadModel::LoadPressure(const Eigen::Vector3d& x, double payload) const {
  const auto b = Basis(Scale(x));
  const double p0 = unloaded.dot(b), p1 = loaded.dot(b);
  return p0 + payload / payload_kg * (p1 - p0);
}

namespace {

using nlohmann::json;

template <class M>
json MatrixJson(const M& m) {
  json rows = json::array();
  for (int r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

template <class V>
json VectorJson(const V& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

// Every bad weights file's error says how to make a good one.
constexpr const char* kMakeOne = " (make one with `crane calibrate` then `crane train`)";

// Reads a key of the expected shape, or throws naming it.
class Reader {
 public:
  Reader(const json& j, const std::string& where) : j_(j), where_(where) {}
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw InputError(fmt::format("{}: key '{}': {}{}", where_, key, what, kMakeOne), key);
  }
  const json& At(const std::string& key) const {
    if (!j_.is_object() || !j_.contains(key)) Fail(key, "missing");
    return j_.at(key);
  }
  double Number(const json& v, const std::string& key) const {
    if (!v.is_number()) Fail(key, fmt::format("expected a number, found {}", v.dump()));
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail(key, "not finite");
    return d;
  }
  template <int R, int C>
  Eigen::Matrix<double, R, C> Matrix(const std::string& key) const {
    const json& v = At(key);
    Eigen::Matrix<double, R, C> m;
    if (C == 1) {
      if (!v.is_array() || v.size() != R) Fail(key, fmt::format("expected {} numbers", R));
      for (int r = 0; r < R; ++r) m(r, 0) = Number(v[r], fmt::format("{}[{}]", key, r));
      return m;
    }
    if (!v.is_array() || v.size() != R) Fail(key, fmt::format("expected {} rows of {} numbers", R, C));
    for (int r = 0; r < R; ++r) {
      if (!v[r].is_array() || v[r].size() != C)
        Fail(fmt::format("{}[{}]", key, r), fmt::format("expected {} numbers", C));
      for (int c = 0; c < C; ++c) m(r, c) = Number(v[r][c], fmt::format("{}[{}][{}]", key, r, c));
    }
    return m;
  }

 private:
  const json& j_;
  std::string where_;
};

}  // namespace

std::string DeflectionEstimator::ToJson() const {
  json j;
  j["format"] = "crane-deflection-estimator";
  j["version"] = kFormatVersion;
  j["inputs"] = {"x_m", "x_k", "x_t"};
  j["outputs"] = {"delta_x", "delta_z"};
  j["units"] = "m";
  j["deflection"] = "tip with payload minus tip without, same cylinder positions";
  j["hidden"] = kHidden;
  const Network& first = members_.front();
  j["x_min"] = VectorJson(first.x_min);
  j["x_max"] = VectorJson(first.x_max);
  j["y_min"] = VectorJson(first.y_min);
  j["y_max"] = VectorJson(first.y_max);
  json members = json::array();
  for (const Network& n : members_) {
    members.push_back({{"W_h", MatrixJson(n.w_h)}, {"b_h", VectorJson(n.b_h)}, {"W_y", MatrixJson(n.w_y)},
                       {"b_y", VectorJson(n.b_y)}});
  }
  j["estimate"] = "mean of the members";
  j["members"] = members;
  j["training"] = {{"method", info_.method},
                   {"data", info_.data},
                   {"payload_kg", info_.payload_kg},
                   {"training_points", info_.training_points},
                   {"held_out_points", info_.held_out_points},
                   {"training_rms_mm", info_.training_rms_mm},
                   {"held_out_rms_mm", info_.held_out_rms_mm},
                   {"held_out_max_mm", info_.held_out_max_mm},
                   {"iterations", info_.iterations},
                   {"members", info_.members}};
  if (payload_) {
    j["payload_model"] = {{"payload_kg", payload_->payload_kg},
                          {"area_ratio", payload_->area_ratio},
                          {"x_min", VectorJson(payload_->x_min)},
                          {"x_max", VectorJson(payload_->x_max)},
                          {"basis", "cubic in scaled x_m, x_k, x_t"},
                          {"unloaded_bar", VectorJson(payload_->unloaded)},
                          {"loaded_bar", VectorJson(payload_->loaded)}};
  }
  return j.dump(2) + "\n";
}

DeflectionEstimator DeflectionEstimator::FromJson(const std::string& text, const std::string& where) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number like 1e400
    throw InputError(fmt::format("{}: not valid JSON: {}{}", where, e.what(), kMakeOne));
  }
  const Reader r(j, where);
  if (r.At("format") != "crane-deflection-estimator") r.Fail("format", "expected \"crane-deflection-estimator\"");
  const json& version = r.At("version");
  if (!version.is_number_integer() ||
      (version != 1 && version != kFormatVersion)) {  // compared as JSON: 4294967297 is not 1
    r.Fail("version",
           fmt::format("this build reads versions 1 and {}, the file has {}", kFormatVersion, version.dump()));
  }
  const json& hidden = r.At("hidden");
  if (!hidden.is_number_integer() || hidden != kHidden) {
    r.Fail("hidden", fmt::format("expected {} hidden units, the file has {}", kHidden, hidden.dump()));
  }
  Network scaling;
  scaling.x_min = r.Matrix<3, 1>("x_min");
  scaling.x_max = r.Matrix<3, 1>("x_max");
  scaling.y_min = r.Matrix<2, 1>("y_min");
  scaling.y_max = r.Matrix<2, 1>("y_max");
  for (int i = 0; i < 3; ++i)
    if (!(scaling.x_max(i) > scaling.x_min(i))) r.Fail("x_max", fmt::format("x_max[{}] must exceed x_min[{}]", i, i));
  for (int i = 0; i < 2; ++i)
    if (!(scaling.y_max(i) > scaling.y_min(i))) r.Fail("y_max", fmt::format("y_max[{}] must exceed y_min[{}]", i, i));
  auto weights = [&](const Reader& m) {
    Network n = scaling;
    n.w_h = m.Matrix<kHidden, kInputs>("W_h");
    n.b_h = m.Matrix<kHidden, 1>("b_h");
    n.w_y = m.Matrix<kOutputs, kHidden>("W_y");
    n.b_y = m.Matrix<kOutputs, 1>("b_y");
    return n;
  };
  std::vector<Network> members;
  if (version == 1) {
    members.push_back(weights(r));  // one network, its weights at the top level
  } else {
    const json& list = r.At("members");
    if (!list.is_array() || list.empty() || list.size() > static_cast<size_t>(kMaxMembers)) {
      r.Fail("members", fmt::format("expected a list of 1 to {} networks", kMaxMembers));
    }
    for (size_t i = 0; i < list.size(); ++i)
      members.push_back(weights(Reader(list[i], fmt::format("{}: members[{}]", where, i))));
  }
  std::optional<PayloadModel> payload;
  if (j.contains("payload_model")) {
    const Reader p(j["payload_model"], where + ": payload_model");
    PayloadModel m;
    m.payload_kg = p.Number(p.At("payload_kg"), "payload_kg");
    m.area_ratio = p.Number(p.At("area_ratio"), "area_ratio");
    if (!(m.payload_kg > 0)) p.Fail("payload_kg", "must be > 0");
    if (!(m.area_ratio > 0 && m.area_ratio < 1)) p.Fail("area_ratio", "must be in (0, 1)");
    m.x_min = p.Matrix<3, 1>("x_min");
    m.x_max = p.Matrix<3, 1>("x_max");
    for (int i = 0; i < 3; ++i)
      if (!(m.x_max(i) > m.x_min(i))) p.Fail("x_max", fmt::format("x_max[{}] must exceed x_min[{}]", i, i));
    m.unloaded = p.Matrix<PayloadModel::kTerms, 1>("unloaded_bar");
    m.loaded = p.Matrix<PayloadModel::kTerms, 1>("loaded_bar");
    payload = m;
  }
  TrainingInfo info;
  if (j.contains("training") && j["training"].is_object()) {
    // Informational, each key optional, but of its type when present (a
    // string where a number belongs is an error naming it, not json's
    // type_error; a count must fit an int before it is converted).
    const json& t = j["training"];
    const Reader tr(t, where + ": training");
    auto text_of = [&](const char* key) {
      if (!t.contains(key)) return std::string();
      if (!t[key].is_string()) tr.Fail(key, fmt::format("expected a string, found {}", t[key].dump()));
      return t[key].get<std::string>();
    };
    auto number_of = [&](const char* key) { return t.contains(key) ? tr.Number(t[key], key) : 0.0; };
    auto count_of = [&](const char* key) {
      const double d = number_of(key);
      if (!(d >= std::numeric_limits<int>::min() && d <= std::numeric_limits<int>::max())) {
        tr.Fail(key, fmt::format("{} is not a count", t[key].dump()));
      }
      return static_cast<int>(d);
    };
    info.method = text_of("method");
    info.data = text_of("data");
    info.payload_kg = number_of("payload_kg");
    info.training_points = count_of("training_points");
    info.held_out_points = count_of("held_out_points");
    info.training_rms_mm = number_of("training_rms_mm");
    info.held_out_rms_mm = number_of("held_out_rms_mm");
    info.held_out_max_mm = number_of("held_out_max_mm");
    info.iterations = count_of("iterations");
    info.members = count_of("members");
  }
  return DeflectionEstimator(std::move(members), info, payload);
}

void DeflectionEstimator::Save(const std::string& path) const {
  io::WriteFileAtomically(path, ToJson());
}

DeflectionEstimator DeflectionEstimator::Load(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(fmt::format("{}: cannot open the estimator's weights{}", path, kMakeOne));
  std::stringstream s;
  s << f.rdbuf();
  return FromJson(s.str(), path);
}

}  // namespace crane::controller
