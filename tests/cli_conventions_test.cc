// The CLI's conventions over every subcommand: --version, the nearest names for a misspelt
// subcommand or option, conversion errors naming the option and its unit, the old spellings of
// file options, the generated bash completion, and one help format.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "tests/test_files.h"

namespace {

struct Result {
  int code;
  std::string out;
};

Result RunShell(const std::string& cmd) {
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {-1, "popen failed: " + cmd};
  std::string out;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}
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
  EXPECT_TRUE(std::regex_search(r.out, std::regex("^crane " CRANE_VERSION " \\(commit [0-9a-f]{12}(-dirty)?\\), MuJoCo " MUJOCO_VERSION "\n$")))
      << r.out;
}

TEST(CliConventions, AMisspeltNameIsExitCode2NamingTheNearest) {
  auto r = RunCrane("rendr lab-path");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("crane: unknown subcommand 'rendr' (did you mean render?)"), std::string::npos) << r.out;
  r = RunCrane("experiment lab-path --duraton 4");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("crane experiment: unknown option '--duraton' (did you mean --duration?)"), std::string::npos) << r.out;
  r = RunCrane("batch s.yaml --jsno");
  EXPECT_NE(r.out.find("unknown option '--jsno' (did you mean --json?)"), std::string::npos) << r.out;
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
  EXPECT_NE(r.out.find("train: --out FILE is deprecated (everywhere else --out is a folder): use --weights-out " + d + "/w.json"),
            std::string::npos) << r.out;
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
    const std::string script = "source " + d + "/crane.bash; COMP_WORDS=(" + words + "); COMP_CWORD=$((${#COMP_WORDS[@]}-1)); "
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
      if (help.find_first_not_of(' ', line + 1) == at) EXPECT_TRUE(words.count(o)) << sub << ": " << o << " not offered";
    }
  }
}

}  // namespace
