#include "apps/cli_base.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>

#include "core/number.h"

namespace crane::apps {

std::vector<double> ParseList(const std::string& option, const std::string& text, std::size_t n) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    const auto v = ParseNumber(item);
    if (!v) throw UsageError(fmt::format("{} '{}': '{}' is not a number", option, text, item));
    out.push_back(*v);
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
  } catch (const crane::InputError& e) {  // usage, scenario, model, weights, campaign, attributes: exit code 2
    fmt::print(stderr, "{}: {}\n", program, e.what());
    return 2;
  } catch (const crane::IoError& e) {  // a file the system would not write: exit code 1, path and reason
    fmt::print(stderr, "{}: {}\n", program, e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}: error: {}\n", program, e.what());
    return 1;
  }
  return 2;
}

}  // namespace crane::apps
