#include "apps/cli_base.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>

namespace crane::apps {

std::vector<double> ParseList(const std::string& option, const std::string& text, std::size_t n) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size() || !std::isfinite(v)) {
      throw UsageError(fmt::format("{} '{}': '{}' is not a number", option, text, item));
    }
    out.push_back(v);
    start = end + 1;
  }
  if (out.size() != n) {
    throw UsageError(fmt::format("{} '{}': expected {} comma-separated numbers, got {}", option, text, n, out.size()));
  }
  return out;
}

int RunCli(CLI::App& app, const std::map<CLI::App*, Action>& actions, int argc, char** argv, const char* program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    for (const auto& [sub, action] : actions)
      if (sub->parsed()) return action();
  } catch (const crane::InputError& e) {  // usage, scenario, model, log: the one mapping to exit code 2
    fmt::print(stderr, "{}: {}\n", program, e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}: error: {}\n", program, e.what());
    return 1;
  }
  return 2;
}

}  // namespace crane::apps
