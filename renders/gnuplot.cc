#include "renders/gnuplot.h"

#include <cstdio>
#include <cstdlib>
#include <fmt/format.h>
#include <sys/wait.h>

#include <fstream>
#include <sstream>

#include "renders/gl_context.h"

namespace crane::renders {

bool GnuplotAvailable() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

void RequireGnuplot() {
  if (!GnuplotAvailable()) {
    throw RenderError("gnuplot is not installed (apt-get install gnuplot-nox, or scripts/setup.sh)");
  }
}

std::string Quoted(std::string s) {
  for (size_t i = s.find('\''); i != std::string::npos; i = s.find('\'', i + 2)) s.insert(i, 1, '\'');
  return s;
}

void Gnuplot(const std::string& script, const std::string& png) {
  const std::string tmp = png + ".tmp", said = png + ".gnuplot.txt";
  // Everything gnuplot says goes to a file beside the PNG: stdout is the subcommand's (its --json), stderr the user's.
  std::FILE* p = popen(fmt::format("gnuplot > '{}' 2>&1", Quoted(said)).c_str(), "w");
  if (!p) throw RenderError("cannot start gnuplot");
  std::fputs(fmt::format("set output '{}'\n", Quoted(tmp)).c_str(), p);
  std::fputs(script.c_str(), p);
  std::fputs("\nunset output\n", p);
  const int status = pclose(p);
  std::stringstream text;
  text << std::ifstream(said).rdbuf();
  std::remove(said.c_str());
  std::string message = text.str();
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok || !message.empty() || std::rename(tmp.c_str(), png.c_str()) != 0) {
    std::remove(tmp.c_str());  // a PNG of an earlier run stays as it was (atomic: written whole or not at all)
    if (message.size() > 600) message = message.substr(0, 600) + " ...";
    throw RenderError(fmt::format("gnuplot {} drawing {}{}{}", ok ? "warned" : "failed", png,
                                  message.empty() ? "" : ": ", message));
  }
}

}  // namespace crane::renders
