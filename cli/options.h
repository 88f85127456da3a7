// Shared option handling for the subcommands: Boost.Program_options errors become UsageError
// with the option named, `--help` prints the command's options, `--format` is checked.
//
//   po::options_description desc("vodoe allan --csv F --column C --rate HZ [options]");
//   desc.add_options()("csv", po::value<std::string>()->required(), "input CSV file") ...;
//   po::variables_map vm;
//   if (!ParseCommandLine(args, desc, {}, vm, out)) return 0;   // --help was printed
//   const OutputFormat format = ParseFormat(vm, {"table", "json"});
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "estimation/linear_model/term_selection.h"

namespace vodoe::cli {

enum class OutputFormat { kTable, kCsv, kJson };

// Parses `args` against `desc` (which should not itself declare --help; it is added here).
// `positional` names the options that bare arguments fill, in order (e.g. {"scenario"}); a last
// name ending in '*' ("results*") takes every remaining bare argument (a vector option).
// Returns false when --help was asked for (the help has been written to `out`).
bool ParseCommandLine(const std::vector<std::string>& args,
                      const boost::program_options::options_description& desc,
                      const std::vector<std::string>& positional,
                      boost::program_options::variables_map& vm, std::ostream& out);

// Adds `--format` with the given choices (the first is the default) to `desc`.
void AddFormatOption(boost::program_options::options_description& desc,
                     const std::vector<std::string>& choices);
// The value of `--format`, checked against `choices`.
OutputFormat ParseFormat(const boost::program_options::variables_map& vm,
                         const std::vector<std::string>& choices);

// The scenario a command flies or prints: the positional `scenario` option (declared with
// default_value("")), or "embedded:thesis" when it was not given at all. A word that was given
// but is empty (`vodoe run ''`, a script's unset variable) is a UsageError, never the default.
std::string ScenarioArgument(const boost::program_options::variables_map& vm);

// The --select rule of `vodoe regress` and `vodoe fit`: "p<ALPHA" (keep terms with p < ALPHA) or
// "topK" (the K terms of largest F); "" = none. Throws UsageError naming the text.
std::optional<estimation::TermSelectionRule> ParseSelectionRule(const std::string& text);

}  // namespace vodoe::cli
