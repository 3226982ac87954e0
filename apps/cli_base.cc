#include "apps/cli_base.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <regex>
#include <sstream>

#include "core/number.h"

namespace crane::apps {

std::vector<double> ParseList(const std::string& option, const std::string& text, std::size_t n) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    const auto v = ParseNumber(item);
    if (!v) throw InputError(fmt::format("{} '{}': '{}' is not a number", option, text, item));
    out.push_back(*v);
    start = end + 1;
  }
  if (out.size() != n) {
    throw InputError(fmt::format("{} '{}': expected {} comma-separated numbers, got {}", option, text, n, out.size()));
  }
  return out;
}

namespace {

size_t Distance(const std::string& a, const std::string& b) {  // Levenshtein's
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}


// `hidden`: also the options --help does not show (an old spelling, DeprecatedOption's).
std::vector<std::string> LongOptions(const CLI::App& app, bool hidden = true) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app.get_options()) {
    if (!hidden && o->get_group().empty()) continue;
    for (const auto& l : o->get_lnames()) names.push_back("--" + l);
  }
  return names;
}

// An unknown subcommand or option, named with the nearest ones, before CLI11's own message.
std::string UnknownName(const CLI::App& app, int argc, char** argv, const char* program) {
  if (argc < 2) return "";
  const std::string first = argv[1];
  if (first.empty() || first[0] == '-') return "";
  const CLI::App* sub = nullptr;
  std::vector<std::string> subcommands;
  for (const CLI::App* s : app.get_subcommands({})) {
    subcommands.push_back(s->get_name());
    if (s->get_name() == first) sub = s;
  }
  if (!sub) {
    return fmt::format("{}: unknown subcommand '{}'{}; `{} --help` lists them", program, first,
                       Nearest(first, subcommands), program);
  }
  const std::vector<std::string> options = LongOptions(*sub);
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") break;  // what follows is positional
    if (a.rfind("--", 0) != 0) continue;
    const std::string name = a.substr(0, a.find('='));
    if (std::find(options.begin(), options.end(), name) == options.end()) {
      return fmt::format("{} {}: unknown option '{}'{}; `{} {} --help` lists them", program, first, name,
                         Nearest(name, options), program, first);
    }
  }
  return "";
}

// CLI11's "Could not convert: --duration = 40s" in the project's words: the option, the value, and
// what it takes, with the unit its help gives in brackets ("Simulated time of each run [s]").
std::string ConversionMessage(const CLI::App& app, const CLI::ConversionError& e, const char* program) {
  static const std::regex form("Could not convert: (\\S+) = (.*)");
  std::smatch m;
  const std::string what = e.what();
  if (!std::regex_match(what, m, form)) return fmt::format("{}: {}", program, what);
  const std::string name = m[1], value = m[2];
  const CLI::Option* option = nullptr;
  std::string where = program;
  for (const CLI::App* s : app.get_subcommands({})) {
    if (!s->parsed()) continue;
    where += " " + s->get_name();
    option = s->get_option_no_throw(name);
  }
  std::string expected = "a value of another type";
  std::string unit;
  if (option) {
    const std::string type = option->get_type_name();
    expected = type == "FLOAT" ? "a number" : type == "INT" ? "a whole number" : type == "UINT" ? "a whole number >= 0"
                                                                                               : "a " + type;
    static const std::regex bracket("\\[([^\\]]+)\\]");
    const std::string help = option->get_description();
    for (auto it = std::sregex_iterator(help.begin(), help.end(), bracket); it != std::sregex_iterator(); ++it) {
      if ((*it)[1].str().find(',') != std::string::npos) continue;  // a range, not a unit
      if ((*it)[1].str() != "-") unit = " in " + (*it)[1].str();
      break;  // the first: the option's own unit
    }
  }
  return fmt::format("{}: {} {}: expected {}{}", where, name, value, expected, unit);
}

// One help format for every subcommand: the option's type (or its choices) beside its name, and
// after its description its range and its default, each said once, in words.
class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_option_opts(const CLI::Option* opt) const override {
    if (opt->get_type_size() == 0) return "";  // a flag
    const Type t = Split(opt->get_type_name());
    std::string s = " " + (t.choices.empty() ? t.base : t.choices);
    if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) s += " ...";
    if (opt->get_required()) s += " REQUIRED";
    return s;
  }
  std::string make_option_desc(const CLI::Option* opt) const override {
    std::string d = opt->get_description();
    const Type t = Split(opt->get_type_name());
    if (!t.range.empty() && d.find("(range") == std::string::npos) d += " (range " + t.range + ")";
    if (!opt->get_default_str().empty() && d.find("(default") == std::string::npos &&
        d.find(" (default)") == std::string::npos)
      d += " (default: " + opt->get_default_str() + ")";
    return d;
  }

 private:
  struct Type {
    std::string base, choices, range;
  };
  // CLI11's "INT:INT in [4 - 100000]", "TEXT:{fast,best}", "INT:NONNEGATIVE".
  static Type Split(const std::string& name) {
    Type t;
    std::stringstream in(name);
    std::string part;
    std::getline(in, t.base, ':');
    static const std::regex range(".* in \\[(.*) - (.*)\\]");
    std::smatch m;
    while (std::getline(in, part, ':')) {
      if (!part.empty() && part.front() == '{') t.choices = part;
      else if (std::regex_match(part, m, range)) t.range = fmt::format("[{}, {}]", m[1].str(), m[2].str());
      else if (part == "NONNEGATIVE") t.range = ">= 0";
      else if (part == "POSITIVE") t.range = "> 0";
    }
    return t;
  }
};

void UseHelpFormat(CLI::App& app) {
  app.formatter(std::make_shared<HelpFormatter>());
  for (CLI::App* sub : app.get_subcommands({})) UseHelpFormat(*sub);
}

}  // namespace

// " (did you mean X or Y?)": the names nearest `word` (a third of its letters wrong at most, or
// names it begins), "" when none is near.
std::string Nearest(const std::string& word, const std::vector<std::string>& names) {
  size_t best = std::max<size_t>(2, word.size() / 3) + 1;
  std::vector<std::string> nearest;
  for (const auto& n : names) {
    const size_t d = n.rfind(word, 0) == 0 && word.size() >= 3 ? 1 : Distance(word, n);
    if (d < best) best = d, nearest.clear();
    if (d == best) nearest.push_back(n);
  }
  if (nearest.empty()) return "";
  std::string s;
  for (size_t i = 0; i < nearest.size(); ++i) s += (i == 0 ? "" : i + 1 == nearest.size() ? " or " : ", ") + nearest[i];
  return " (did you mean " + s + "?)";
}

void DeprecatedOption(CLI::App& sub, const std::string& old_name, const std::string& current, std::string& target) {
  const std::string where = sub.get_name();
  sub.add_option_function<std::string>(old_name, [&target, where, old_name, current](const std::string& v) {
       target = v;
       fmt::print(stderr, "{}: {} FILE is deprecated (everywhere else --out is a folder): use {} {}\n", where, old_name,
                  current, v);
     })
      ->group("");  // hidden from --help and the completion
}

std::string BashCompletion(const CLI::App& app, const std::string& program) {
  std::string function = "_" + program;
  std::replace(function.begin(), function.end(), '-', '_');
  std::string subcommands, cases;
  for (const CLI::App* s : app.get_subcommands({})) {
    subcommands += s->get_name() + " ";
    std::string options;
    for (const auto& o : LongOptions(*s, false)) options += o + " ";
    // The choices of an option with a fixed set (--quality fast|best) follow it.
    std::string values;
    for (const CLI::Option* o : s->get_options()) {
      const std::string type = o->get_type_name();
      const size_t open = type.find('{'), close = type.find('}');
      if (o->get_lnames().empty() || open == std::string::npos || close == std::string::npos || close < open) continue;
      std::string words = type.substr(open + 1, close - open - 1);
      std::replace(words.begin(), words.end(), ',', ' ');
      values += fmt::format("        --{}) COMPREPLY=($(compgen -W \"{}\" -- \"$cur\")); return ;;\n",
                            o->get_lnames()[0], words);
    }
    cases += fmt::format("    {})\n      case \"$prev\" in\n{}      esac\n      opts=\"{}\" ;;\n", s->get_name(),
                         values, options.empty() ? options : options.substr(0, options.size() - 1));
  }
  std::string top;
  for (const auto& o : LongOptions(app, false)) top += " " + o;
  return fmt::format(R"(# bash completion for {0}: generated by `{0} completion` from the CLI's own definition
# (apps/cli_base.cc, BashCompletion); installed as share/bash-completion/completions/{0}.
{1}() {{
  local cur=${{COMP_WORDS[COMP_CWORD]}} prev=${{COMP_WORDS[COMP_CWORD-1]}} opts
  if [ "$COMP_CWORD" -eq 1 ]; then
    COMPREPLY=($(compgen -W "{2}{3}" -- "$cur"))
    return
  fi
  case "${{COMP_WORDS[1]}}" in
{4}    *) return ;;
  esac
  if [[ $cur == -* ]]; then
    COMPREPLY=($(compgen -W "$opts" -- "$cur"))
  else
    COMPREPLY=($(compgen -f -- "$cur"))
  fi
}}
complete -o filenames -F {1} {0}
)",
                     program, function, subcommands.substr(0, subcommands.size() - 1), top, cases);
}

int RunCli(CLI::App& app, const std::map<CLI::App*, Action>& actions, int argc, char** argv, const char* program) {
  UseHelpFormat(app);
  if (const std::string unknown = UnknownName(app, argc, argv, program); !unknown.empty()) {
    fmt::print(stderr, "{}\n", unknown);
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ConversionError& e) {
    fmt::print(stderr, "{}\n", ConversionMessage(app, e, program));
    return 2;
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    for (const auto& [sub, action] : actions)
      if (sub->parsed()) return action();
  } catch (const std::exception& e) {  // core/errors.h: the one mapping to an exit code
    fmt::print(stderr, "{}\n", ExitMessage(program, e));
    return ExitCodeOf(e);
  }
  return 2;
}

}  // namespace crane::apps
