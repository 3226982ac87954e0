#include "runtime/deploy_log.h"

#include <fmt/format.h>

#include <sstream>
#include <vector>

#include "core/number.h"
#include "controller/io/control_period.h"

namespace crane::runtime {

std::string LogHeaderLine(const LogMode& m) {
  return fmt::format("{}mode {}, sync_timeout_s {:g}, period_s {:g}, max_missed_cycles {}{}", kLogHeader,
                     m.sync ? "sync" : "realtime", m.sync_timeout_s, m.period_s, m.max_missed_cycles,
                     m.sync ? "" : fmt::format(", time_scale {}", m.time_scale));
}

bool IsControllerFrame(const can::Frame& f) {
  return f.kind == can::Kind::kData && f.extended &&
         (f.id == can::kValveCommand[0] || f.id == can::kValveCommand[1] || f.id == can::kValveCommand[2] ||
          f.id == can::kHeartbeat);
}

bool ParseLogHeader(const std::string& line, LogMode& m, std::string& why) {
  const std::string prefix = kLogHeader;
  if (line.rfind(prefix, 0) != 0) return why = "not a crane deploy header", false;
  std::vector<std::string> parts;
  std::stringstream in(line.substr(prefix.size()));
  for (std::string p; std::getline(in, p, ',');) parts.push_back(!p.empty() && p[0] == ' ' ? p.substr(1) : p);
  // Real time adds time_scale (older logs lack it: 1).
  if (parts.size() != 4 && !(parts.size() == 5 && parts[0] == "mode realtime")) {
    return why =
               "the header has not the fields 'mode, sync_timeout_s, period_s, max_missed_cycles' (and in real time "
               "'time_scale')",
           false;
  }
  auto value = [&](int i, const char* key) -> std::optional<double> {
    const std::string k = std::string(key) + " ";
    if (parts[i].rfind(k, 0) != 0) return std::nullopt;
    return ParseNumber(parts[i].substr(k.size()));
  };
  if (parts[0] != "mode sync" && parts[0] != "mode realtime")
    return why = fmt::format("'{}' is not 'mode sync' or 'mode realtime'", parts[0]), false;
  m.sync = parts[0] == "mode sync";
  const auto timeout = value(1, "sync_timeout_s"), period = value(2, "period_s"),
             missed = value(3, "max_missed_cycles");
  // The bounds crane deploy itself accepts (--sync-timeout; the fixed 10 ms period; CanCrane's 3 cycles).
  if (!timeout || !(*timeout >= 0.01 && *timeout <= 3600))
    return why = fmt::format("'{}': expected sync_timeout_s in [0.01, 3600]", parts[1]), false;
  if (!period || *period != controller::kControlPeriod) {
    return why = fmt::format("'{}': expected period_s {:g}", parts[2], controller::kControlPeriod), false;
  }
  if (!missed || !(*missed >= 1 && *missed <= 100) || *missed != static_cast<int>(*missed)) {
    return why = fmt::format("'{}': expected max_missed_cycles, a whole number in [1, 100]", parts[3]), false;
  }
  m.time_scale = 1.0;
  if (parts.size() == 5) {
    const auto scale = value(4, "time_scale");  // crane deploy's --time-scale bounds
    if (!scale || !(*scale >= 0.01 && *scale <= 100))
      return why = fmt::format("'{}': expected time_scale in [0.01, 100]", parts[4]), false;
    m.time_scale = *scale;
  }
  m.sync_timeout_s = *timeout;
  m.period_s = *period;
  m.max_missed_cycles = static_cast<int>(*missed);
  return true;
}

}  // namespace crane::runtime
