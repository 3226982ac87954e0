// The CLI's common ground, for the workstation's `crane` and the target's
// `crane-deploy` alike: the subcommand registry and the one place where
// errors are printed and become exit codes (RunCli, by core/errors.h). No MuJoCo.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/errors.h"

namespace crane::apps {

// A subcommand registers its options on `sub` and returns the action to run
// after parsing; the action returns the process exit code.
using Action = std::function<int()>;

// Parses the command line and runs the chosen subcommand. Exit codes: the
// action's (0 success, 1 a check or run failed); 2 for bad usage or any
// InputError (the message names the file, option or value); 1 for any other
// error.
int RunCli(CLI::App& app, const std::map<CLI::App*, Action>& actions, int argc, char** argv, const char* program);

// An old spelling of an option that still works: `old_name VALUE` sets `target` as `current` does,
// with a note on stderr naming the new spelling; hidden from --help.
void DeprecatedOption(CLI::App& sub, const std::string& old_name, const std::string& current, std::string& target);

// The bash completion script of `app` (its subcommands, their long options, the choices of an
// option with a fixed set), for `program`: generated from the definition, never written by hand.
std::string BashCompletion(const CLI::App& app, const std::string& program);

// Parses "a,b,c" into exactly n numbers; throws InputError naming the option.
// " (did you mean X or Y?)": the names nearest `word`, "" when none is near (unknown subcommands,
// options and names).
std::string Nearest(const std::string& word, const std::vector<std::string>& names);

std::vector<double> ParseList(const std::string& option, const std::string& text, std::size_t n);

// The bus subcommands (apps/deploy_cmd.cc), in both programs.
Action AddDeploy(CLI::App& sub);
Action AddReplay(CLI::App& sub);
Action AddCanProxy(CLI::App& sub);

}  // namespace crane::apps
