#include "backends/deploy/replay.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>

#include "backends/can/can_crane.h"
#include "controller/deflection_controller.h"
#include "core/atomic_file.h"
#include "core/errors.h"

namespace crane::deploy {
namespace {

// Plays the crane's frames of a log: Receive hands out those stamped up to `now`.
class LogTransport : public can::Transport {
 public:
  explicit LogTransport(std::deque<std::pair<double, can::Frame>> frames) : frames_(std::move(frames)) {}
  void Send(const can::Frame&) override {}  // the controller's commands go to the CSV, not back into the log
  bool Receive(can::Frame& f, double) override {
    // Half of candump's microsecond: an absolute stamp (1.7e9 s) minus the first keeps
    // about 2e-7 s of rounding, which must not put a frame one cycle late.
    if (frames_.empty() || frames_.front().first > now_ + 0.5e-6) return false;
    f = frames_.front().second;
    frames_.pop_front();
    return true;
  }
  const std::string& name() const override { return name_; }
  double now_ = 0.0;

 private:
  std::deque<std::pair<double, can::Frame>> frames_;
  std::string name_ = "replay";
};

}  // namespace

// Bounds on what a log may be (docs/can.md, "Replay").
constexpr std::size_t kMaxLineLength = 512;  // [characters]; candump's lines here are under 100
constexpr double kMaxJump = 5.0;             // [s] between consecutive lines
constexpr double kMaxDuration = 3600.0;      // [s] of log time: at most 360000 replayed cycles
constexpr std::size_t kMaxFrames = 5000000;  // crane frames kept (an hour at 100 Hz is 1.44 million)

ReplayResult Replay(const std::string& log, const scenario::Scenario& scenario,
                    const controller::DeflectionEstimator* estimator, const std::string& csv_path) {
  std::error_code ec;
  if (std::filesystem::is_directory(log, ec)) throw InputError(fmt::format("{}: is a directory, not a candump log", log));
  std::ifstream in(log, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the log: {}", log, std::strerror(errno)));
  std::deque<std::pair<double, can::Frame>> frames;
  std::string line, why, iface;
  double t0 = NAN, previous = NAN;
  long n = 0;
  auto bad = [&](const std::string& what) { return InputError(fmt::format("{}:{}: {}", log, n, what)); };
  for (;;) {
    // One line, bounded; CRLF read exactly like LF.
    line.clear();
    bool eol = false;
    for (int c; (c = in.get()) != std::char_traits<char>::eof();) {
      if (c == '\n') {
        eol = true;
        break;
      }
      if (line.size() == kMaxLineLength) {
        ++n;
        throw bad(fmt::format("line longer than {} characters", kMaxLineLength));
      }
      line.push_back(static_cast<char>(c));
    }
    if (in.bad()) throw InputError(fmt::format("{}: read error: {}", log, std::strerror(errno)));
    if (!eol && line.empty()) break;  // the end
    ++n;
    if (!eol) throw bad("no end of line: the log is truncated");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || can::IsCandumpComment(line)) continue;
    double t = 0;
    can::Frame f;
    if (!can::ParseCandumpLine(line, t, iface, f, why)) throw bad(why);
    if (!std::isfinite(t)) throw bad("the timestamp is not finite");
    if (std::isnan(t0)) t0 = previous = t;
    if (t < previous) throw bad(fmt::format("the timestamp goes backwards ({:.6f} after {:.6f})", t, previous));
    if (t - previous > kMaxJump) {
      throw bad(fmt::format("the timestamp jumps {:.3f} s ({:.6f} after {:.6f}; at most {} s between lines)", t - previous, t,
                            previous, kMaxJump));
    }
    if (t - t0 > kMaxDuration) throw bad(fmt::format("the log is longer than {} s, replay's bound", kMaxDuration));
    previous = t;
    if (f.kind == can::Kind::kData && f.extended &&
        (f.id == can::kValveCommand[0] || f.id == can::kValveCommand[1] || f.id == can::kValveCommand[2] ||
         f.id == can::kHeartbeat)) {
      continue;  // the recorded controller's own frames
    }
    if (frames.size() == kMaxFrames) throw bad(fmt::format("more than {} crane frames, replay's bound", kMaxFrames));
    frames.push_back({t - t0, f});
  }
  if (frames.empty()) throw InputError(fmt::format("{}: no crane frames in the log", log));
  const double end = frames.back().first;
  LogTransport bus(std::move(frames));
  can::CanCrane crane(bus);
  const auto& spec = scenario.run;
  controller::DeflectionController ctrl(spec.controller, estimator);
  if (csv_path.empty()) throw InputError("replay: no output CSV path");
  io::AtomicFile file(csv_path);
  file.OpenOrThrow();
  file.Write("time_s,status,x_main_m,x_knuckle_m,x_telescope_m,u_comp,u_main,u_knuckle,u_telescope\n");
  ReplayResult r;
  controller::CraneState state;
  bool path_set = false;
  crane.Configure(0.0);  // no handshake: the log is what the crane said
  crane.Activate(0.0);
  for (long k = 0; k * 0.01 <= end + 1e-9; ++k) {
    const double t = k * 0.01;
    bus.now_ = t;
    const auto status = crane.Read(t, 0.01, state);
    controller::ValveCommand cmd;
    double u_comp = 0;
    if (status == controller::IoStatus::kOk) {
      // As deploy: the path starts at the first measured pose.
      if (!path_set) ctrl.SetPath(scenario::PathFromMeasured(spec, state.position));
      path_set = true;
      const auto& o = ctrl.Step(state);
      cmd = o.command;
      u_comp = o.u_comp;
    }
    file.Print("{:.2f},{},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{:.6g}\n", t, static_cast<int>(status),
               state.position[0], state.position[1], state.position[2], u_comp, cmd.u[0], cmd.u[1], cmd.u[2]);
    ++r.cycles;
  }
  file.CommitOrThrow();
  r.fault = crane.fault();
  return r;
}

}  // namespace crane::deploy
