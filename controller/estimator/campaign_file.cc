#include "controller/estimator/campaign_file.h"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <map>

#include "controller/kinematics/nominal.h"
#include "controller/load_pressure.h"
#include "core/atomic_file.h"
#include "core/number.h"
#include <sstream>

namespace crane::controller {

const char* const kCampaignHeader = "point,payload_kg,x_m_m,x_k_m,x_t_m,tip_x_m,tip_z_m,p_a_main_pa,p_b_main_pa";

std::vector<Measurement> ReadCampaign(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(fmt::format("{}: cannot open the campaign file", path));
  std::string line;
  if (!std::getline(f, line) || line != kCampaignHeader) {
    throw InputError(fmt::format("{}:1: expected the header '{}'", path, kCampaignHeader));
  }
  static const char* names[] = {"point", "payload_kg", "x_m_m", "x_k_m", "x_t_m", "tip_x_m", "tip_z_m",
                                "p_a_main_pa", "p_b_main_pa"};
  constexpr size_t kColumns = 9;
  std::vector<Measurement> rows;
  int n = 1;
  while (std::getline(f, line)) {
    ++n;
    if (line.empty()) continue;
    std::vector<double> v;
    std::stringstream s(line);
    std::string item;
    int col = 0;
    while (std::getline(s, item, ',')) {
      if (col >= static_cast<int>(kColumns))
        throw InputError(fmt::format("{}:{}: more than {} columns", path, n, kColumns));
      const auto d = ParseNumber(item);
      if (!d)
        throw InputError(fmt::format("{}:{}: column '{}': '{}' is not a number", path, n, names[col], item),
                         names[col]);
      v.push_back(*d);
      ++col;
    }
    if (v.size() != kColumns) {
      throw InputError(fmt::format("{}:{}: expected {} columns, found {}", path, n, kColumns, v.size()));
    }
    if (v[0] != std::floor(v[0]) || v[0] < 0) {
      throw InputError(fmt::format("{}:{}: column 'point': '{}' is not a pose number", path, n, v[0]));
    }
    if (v[1] < 0) throw InputError(fmt::format("{}:{}: column 'payload_kg': {} is negative", path, n, v[1]));
    rows.push_back({static_cast<int>(v[0]), v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8]});
  }
  if (rows.empty()) throw InputError(fmt::format("{}: no measurements", path));
  return rows;
}

void WriteCampaign(const std::string& path, const std::vector<Measurement>& rows) {
  io::AtomicFile out(path);
  out.OpenOrThrow();
  out.Print("{}\n", kCampaignHeader);
  for (const auto& r : rows) {
    out.Print("{},{:g},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.1f},{:.1f}\n", r.point, r.payload_kg, r.x_m, r.x_k,
               r.x_t, r.tip_x, r.tip_z, r.p_a_main, r.p_b_main);
  }
  out.CommitOrThrow();
}

std::vector<Sample> DeflectionSamples(const std::vector<Measurement>& rows, double payload_kg,
                                      const std::string& where, double area_ratio) {
  std::map<int, std::pair<const Measurement*, const Measurement*>> poses;
  for (const auto& r : rows) {
    auto& p = poses[r.point];
    if (r.payload_kg == 0.0) {
      if (p.first) throw InputError(fmt::format("{}: pose {} is measured twice without payload", where, r.point));
      p.first = &r;
    } else if (r.payload_kg == payload_kg) {
      if (p.second)
        throw InputError(fmt::format("{}: pose {} is measured twice with {} kg", where, r.point, payload_kg));
      p.second = &r;
    }
  }
  std::vector<Sample> out;
  for (const auto& [point, p] : poses) {
    if (!p.first || !p.second) {
      throw InputError(fmt::format("{}: pose {} lacks its measurement {}", where, point,
                                      p.first ? fmt::format("with {} kg", payload_kg) : "without payload"));
    }
    // The two readings are not at the same cylinder positions (a driven crane's
    // loops stop within their deadbands, the cylinders give under the payload),
    // and the tracker's difference holds the rigid motion between them. The
    // nominal kinematics removes it: delta is the deflection at the unloaded
    // reading's positions, the definition of eq. 30.
    const kinematics::CylinderPositions xu{p.first->x_m, p.first->x_k, p.first->x_t},
        xl{p.second->x_m, p.second->x_k, p.second->x_t};
    const auto fu = kinematics::TipOf(NominalGeometry(), xu),
               fl = kinematics::TipOf(NominalGeometry(), xl);
    if (!fu || !fl) {
      throw InputError(fmt::format("{}: pose {}: cylinder positions ({:.4f}, {:.4f}, {:.4f}) m outside the nominal "
                                   "linkages' range", where, point, (fu ? xl : xu).x_m, (fu ? xl : xu).x_k,
                                   (fu ? xl : xu).x_t));
    }
    Sample s;
    s.x = Eigen::Vector3d(xu.x_m, xu.x_k, xu.x_t);
    s.delta = Eigen::Vector2d(p.second->tip_x - p.first->tip_x - (fl->x - fu->x),
                              p.second->tip_z - p.first->tip_z - (fl->z - fu->z));
    s.p_load_unloaded_bar = LoadPressureBar(p.first->p_a_main, p.first->p_b_main, area_ratio);
    s.p_load_loaded_bar = LoadPressureBar(p.second->p_a_main, p.second->p_b_main, area_ratio);
    out.push_back(s);
  }
  return out;
}

void SplitHeldOut(const std::vector<Sample>& all, int every, std::vector<Sample>& train,
                  std::vector<Sample>& held_out) {
  train.clear();
  held_out.clear();
  for (size_t i = 0; i < all.size(); ++i)
    (every >= 2 && i % static_cast<size_t>(every) == static_cast<size_t>(every) - 1 ? held_out : train)
        .push_back(all[i]);
}

DeflectionEstimator TrainOnCampaign(const std::vector<Measurement>& rows, double payload_kg, const std::string& source,
                                    TrainingOptions t, int held_out_every) {
  std::vector<Sample> train, held_out;
  SplitHeldOut(DeflectionSamples(rows, payload_kg, source), held_out_every, train, held_out);
  if (train.size() < 10) throw InputError(fmt::format("{}: {} training poses are too few", source, train.size()));
  t.payload_kg = payload_kg;
  const auto e = Train(train, held_out, t);
  auto info = e.info();
  info.data = source;
  info.payload_kg = payload_kg;
  return e.WithInfo(info);
}

}  // namespace crane::controller
