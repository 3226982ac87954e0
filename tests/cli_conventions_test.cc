// The CLI's conventions over every subcommand: --version, the nearest names for a misspelt
// subcommand or option, conversion errors naming the option and its unit, the old spellings of
// file options, the generated bash completion, and one help format.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "tests/run_shell.h"
#include "tests/test_files.h"

namespace {

using crane::tests::Result;
using crane::tests::RunShell;
Result RunCrane(const std::string& args) { return RunShell(std::string(CRANE_BIN) + " " + args + " 2>&1"); }

// The subcommands, from the top-level help ("  NAME  what it does" under "Subcommands:").
std::vector<std::string> Subcommands() {
  const std::string help = RunCrane("--help").out;
  std::vector<std::string> names;
  const size_t at = help.find("Subcommands:");
  if (at == std::string::npos) return names;
  std::istringstream in(help.substr(at));
  std::string line;
  std::getline(in, line);
  static const std::regex row("^  ([a-z][a-z-]*)\\s.*");
  std::smatch m;
  while (std::getline(in, line))
    if (std::regex_match(line, m, row)) names.push_back(m[1]);
  return names;
}

TEST(CliConventions, VersionNamesTheProjectItsCommitAndMuJoCo) {
  const auto r = RunCrane("--version");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(std::regex_search(
      r.out, std::regex("^crane " CRANE_VERSION " \\(commit [0-9a-f]{12}(-dirty)?\\), MuJoCo " MUJOCO_VERSION "\n$")))
      << r.out;
}

TEST(CliConventions, AMisspeltNameIsExitCode2NamingTheNearest) {
  auto r = RunCrane("rendr lab-path");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("crane: unknown subcommand 'rendr' (did you mean render?)"), std::string::npos) << r.out;
  r = RunCrane("experiment lab-path --duraton 4");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("crane experiment: unknown option '--duraton' (did you mean --duration?)"), std::string::npos)
      << r.out;
  r = RunCrane("batch s.yaml --jsno");
  EXPECT_NE(r.out.find("unknown option '--jsno' (did you mean --json?)"), std::string::npos) << r.out;
  r = RunCrane("render lab-pat");  // a name, not an option: the same
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("'lab-pat' is not an experiment (lab-path, sim-path, impulse) (did you mean lab-path?)"),
            std::string::npos)
      << r.out;
  r = RunCrane("qqqqqqqqqq");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown subcommand 'qqqqqqqqqq'; `crane --help` lists them"), std::string::npos) << r.out;
}

TEST(CliConventions, AValueThatDoesNotConvertNamesTheOptionAndItsUnit) {
  auto r = RunCrane("experiment lab-path --duration 40s");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("crane experiment: --duration 40s: expected a number in s\n"), std::string::npos) << r.out;
  r = RunCrane("render impulse --width wide");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("crane render: --width wide: expected a whole number in px"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("Could not convert"), std::string::npos) << r.out;
}

TEST(CliConventions, OutIsAFolderAndTheOldFileSpellingsStillWork) {
  const std::string d = crane::test::Dir("cli_old_spellings");
  const std::string bad = crane::test::Write(d, "bad.csv", "x_m_m,x_k_m\n0.4,x\n");
  const auto r = RunCrane("train " + bad + " --out " + d + "/w.json");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("train: --out FILE is deprecated (everywhere else --out is a folder): use --weights-out " + d +
                       "/w.json"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(bad), std::string::npos) << "the old spelling reached the action: " << r.out;
  for (const char* sub : {"calibrate", "train", "replay"}) {
    const std::string help = RunCrane(std::string(sub) + " --help").out;
    EXPECT_EQ(help.find("--out"), std::string::npos) << sub << ": --out is for folders:\n" << help;
  }
}

TEST(CliConventions, TheBashCompletionIsGeneratedFromEveryOption) {
  const std::string d = crane::test::Dir("cli_completion");
  const auto r = RunCrane("completion > " + d + "/crane.bash");
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_EQ(RunShell("bash -n " + d + "/crane.bash 2>&1").code, 0);
  // Completes as bash would: the words so far, the function's answer.
  auto complete = [&](const std::string& words) {
    const std::string script = "source " + d + "/crane.bash; COMP_WORDS=(" + words +
                               "); COMP_CWORD=$((${#COMP_WORDS[@]}-1)); "
                               "_crane; echo \"${COMPREPLY[*]}\"";
    return RunShell("bash -c '" + script + "' 2>&1").out;
  };
  EXPECT_EQ(complete("crane ren"), "render\n");
  EXPECT_EQ(complete("crane render --qu"), "--quality\n");
  EXPECT_EQ(complete("crane render --quality \"\""), "fast best\n");
  EXPECT_EQ(complete("crane --vers"), "--version\n");
  EXPECT_EQ(complete("crane train --o"), "\n") << "the old spelling is not offered";
  // Every subcommand's every option in its --help is offered.
  const auto subs = Subcommands();
  ASSERT_GE(subs.size(), 15u);
  static const std::regex option("--[a-z][a-z0-9-]*");
  for (const auto& sub : subs) {
    const std::string help = RunCrane(sub + " --help").out;
    const std::string offered = complete("crane " + sub + " --");
    std::set<std::string> words;
    std::istringstream in(offered);
    for (std::string w; in >> w;) words.insert(w);
    for (auto it = std::sregex_iterator(help.begin(), help.end(), option); it != std::sregex_iterator(); ++it) {
      const std::string o = it->str();
      const auto at = static_cast<size_t>(it->position());
      if (at > 0 && help[at - 1] != ' ' && help[at - 1] != ',') continue;  // inside a word
      if (help.compare(at, o.size() + 1, o + " ") != 0 && help.compare(at, o.size() + 1, o + "\n") != 0 &&
          help.compare(at, o.size() + 1, o + ",") != 0 && help.compare(at, o.size() + 1, o + "=") != 0)
        continue;
      // The option's own row: "  --name ..." at the start of a line.
      const size_t line = help.rfind('\n', at);
      if (help.find_first_not_of(' ', line + 1) != at && help.compare(line + 1, 2, "  ") != 0) continue;
      if (help.find_first_not_of(' ', line + 1) == at)
        EXPECT_TRUE(words.count(o)) << sub << ": " << o << " not offered";
    }
  }
}

// --json on the subcommands that print results, batch and batch-merge among them: one object,
// nothing else on stdout, the exit code as without it.
TEST(CliConventions, BatchAndMergePrintTheirReportAsJson) {
  const std::string d = crane::test::Dir("cli_batch_json");
  crane::test::Write(d, "tiny.yaml", "name: tiny\nduration: 8\npath:\n  from: [0.395, 0.6151, 3.288]\n");
  crane::test::Write(d, "s.yaml", "base: tiny.yaml\nproduct:\n  payload: [200, 300]\n");
  const auto r =
      RunShell(std::string(CRANE_BIN) + " batch " + d + "/s.yaml --jobs 2 --json --out " + d + "/out 2>/dev/null");
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.out;
  const auto j = nlohmann::ordered_json::parse(r.out);
  EXPECT_EQ(j["sweep"], "s");
  EXPECT_EQ(j["cases"], 2);
  EXPECT_EQ(j["summary_json"], d + "/out/summary.json");
  const auto summary = nlohmann::ordered_json::parse(crane::test::ReadAll(d + "/out/summary.json"));
  EXPECT_EQ(j["statistics"], summary["statistics"]);
  EXPECT_EQ(j["verdicts"], summary["verdicts"]);
  EXPECT_EQ(r.code, j["out_of_spec"]["count"].get<int>() == 0 ? 0 : 1);
  const auto m =
      RunShell(std::string(CRANE_BIN) + " batch-merge " + d + "/out --json --out " + d + "/merged 2>/dev/null");
  const auto mj = nlohmann::ordered_json::parse(m.out);
  EXPECT_EQ(mj["cases"], 2);
  EXPECT_EQ(mj["statistics"], summary["statistics"]);
  EXPECT_TRUE(mj["missing"].empty());
}

// A scenario file given to experiment or render (which take a name) is pointed at `crane run`.
TEST(CliConventions, AScenarioFileForAnExperimentNamesCraneRun) {
  for (const char* sub : {"experiment", "render"}) {
    const auto r = RunCrane(std::string(sub) + " mine.yaml");
    EXPECT_EQ(r.code, 2) << sub << ": " << r.out;
    EXPECT_NE(r.out.find("mine.yaml is a scenario file: `crane run mine.yaml` runs it"), std::string::npos) << r.out;
  }
  EXPECT_NE(RunCrane("experiment --help").out.find("{lab-path,sim-path,impulse}"), std::string::npos);
}

// Every subcommand that prints results has --json (the completion script is no result); the bus's
// test equipment too: can-proxy, left idle, prints its counts as one JSON object and nothing else.
TEST(CliConventions, EverySubcommandThatPrintsResultsHasJson) {
  const auto subs = Subcommands();
  ASSERT_GE(subs.size(), 15u);
  for (const auto& sub : subs) {
    if (sub == "completion") continue;
    const auto r = RunCrane(sub + " --help");
    EXPECT_NE(r.out.find("\n  --json"), std::string::npos) << sub << " has no --json:\n" << r.out;
  }
  // Ports the system has free now (fixed ones could be another test's, run beside this one).
  auto free_port = [] {
    const int fd = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t n = sizeof(a);
    const bool ok = fd >= 0 && bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0 &&
                    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n) == 0;
    if (fd >= 0) close(fd);
    return ok ? static_cast<int>(ntohs(a.sin_port)) : 0;
  };
  std::array<int, 4> port{};
  std::set<int> taken;
  for (int& q : port) {
    for (int tries = 0; tries < 20 && (q == 0 || taken.count(q)); ++tries) q = free_port();
    ASSERT_TRUE(q != 0 && !taken.count(q)) << "no free UDP port";
    taken.insert(q);
  }
  const std::string err = crane::test::Dir("cli_proxy_json") + "/proxy.err";
  const auto p = RunShell(std::string(CRANE_BIN) + " can-proxy --controller udp:" + std::to_string(port[0]) + ":" +
                          std::to_string(port[1]) + " --ecu udp:" + std::to_string(port[2]) + ":" +
                          std::to_string(port[3]) + " --idle 0.2 --json 2>" + err);
  ASSERT_EQ(p.code, 0) << p.out << crane::test::ReadAll(err);
  const auto j = nlohmann::ordered_json::parse(p.out);
  EXPECT_EQ(j["to_ecu"], 0);
  EXPECT_EQ(j["to_controller"], 0);
  EXPECT_EQ(j["injected"].size(), 6u) << j;
  EXPECT_TRUE(j["ended"].is_string()) << j;
}

// One help format over every subcommand: the option column is the name and its type (or its
// choices), never CLI11's "=DEFAULT" or ":RANGE"; a default is written "(default: X)", a range
// "(range [a, b])"; every real-valued option names its unit in brackets ("[-]": none).
TEST(CliConventions, EverySubcommandsHelpHasOneFormat) {
  const auto subs = Subcommands();
  ASSERT_GE(subs.size(), 15u);
  static const std::regex row("^  (-[^ ]*(?: [^ ]+)*?)(?:  +(.*))?$");
  static const std::regex old_default("\\(default [^:]");
  static const std::regex unit("\\[[^\\],]+\\]");
  int options = 0, floats = 0;
  for (const auto& sub : subs) {
    const auto r = RunCrane(sub + " --help");
    ASSERT_EQ(r.code, 0) << sub << ":\n" << r.out;
    std::istringstream in(r.out);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    for (size_t i = 0; i < lines.size(); ++i) {
      std::smatch m;
      if (lines[i].rfind("  -", 0) != 0 || !std::regex_match(lines[i], m, row)) continue;
      const std::string column = m[1];
      // A long name's description is on the next line, indented.
      const std::string desc = m[2].matched ? m[2].str() : (i + 1 < lines.size() ? lines[i + 1] : "");
      ++options;
      EXPECT_EQ(column.find('='), std::string::npos) << sub << ": a default in the option column: " << lines[i];
      EXPECT_EQ(column.find(':'), std::string::npos) << sub << ": a type suffix in the option column: " << lines[i];
      EXPECT_FALSE(std::regex_search(desc, old_default)) << sub << ": write defaults as (default: X): " << desc;
      if (column.find(" FLOAT") != std::string::npos) {
        ++floats;
        EXPECT_TRUE(std::regex_search(desc, unit)) << sub << ": " << column << " names no unit: " << desc;
      }
    }
  }
  EXPECT_GE(options, 100);
  EXPECT_GE(floats, 20);
  // Ranges and defaults, from the validators and from the options' own words.
  const std::string calibrate = RunCrane("calibrate --help").out;
  EXPECT_NE(calibrate.find("Poses over the workspace (range [4, 100000]) (default: 400)"), std::string::npos)
      << calibrate;
  EXPECT_NE(calibrate.find("--jobs INT"), std::string::npos) << calibrate;
  const std::string experiment = RunCrane("experiment --help").out;
  EXPECT_NE(experiment.find("Payload [kg] (range [0, 5000]) (default: the scenario's, 581)"), std::string::npos)
      << experiment;
  EXPECT_NE(experiment.find("Simulated time of each run [s] (range (0, 36000])"), std::string::npos) << experiment;
  const std::string render = RunCrane("render --help").out;
  EXPECT_NE(render.find("--quality {fast,best}"), std::string::npos) << render;
  EXPECT_NE(render.find("(default: fast)"), std::string::npos) << render;
}

}  // namespace
