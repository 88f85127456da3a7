#include "cli/options.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include "cli/command.h"

namespace po = boost::program_options;

namespace vodoe::cli {
namespace {

bool AllDigits(const std::string& s, std::size_t from) {
  return s.size() > from && s.find_first_not_of("0123456789", from) == std::string::npos;
}

// Checks the words given to integer and real options before Boost converts them: its
// lexical_cast wraps "-1" into 18446744073709551615 for an unsigned option and accepts "nan"
// for a real one. Names the option, the word and the range.
void CheckNumberWords(const po::parsed_options& parsed, const po::options_description& all) {
  for (const po::option& opt : parsed.options) {
    const po::option_description* d = all.find_nothrow(opt.string_key, false);
    if (d == nullptr) continue;
    const po::value_semantic* v = d->semantic().get();
    const std::string name = "--" + opt.string_key;
    for (const std::string& word : opt.value) {
      if (dynamic_cast<const po::typed_value<std::uint64_t>*>(v) != nullptr ||
          dynamic_cast<const po::typed_value<unsigned>*>(v) != nullptr) {
        const bool is_u64 = dynamic_cast<const po::typed_value<std::uint64_t>*>(v) != nullptr;
        const std::string max = is_u64 ? std::to_string(std::numeric_limits<std::uint64_t>::max())
                                       : std::to_string(std::numeric_limits<unsigned>::max());
        bool ok = AllDigits(word, 0);
        if (ok) {
          try {
            const unsigned long long x = std::stoull(word);
            ok = is_u64 || x <= std::numeric_limits<unsigned>::max();
          } catch (const std::exception&) {
            ok = false;
          }
        }
        if (!ok) throw UsageError(name + " must be a whole number from 0 to " + max + ", not '" + word + "'");
      } else if (dynamic_cast<const po::typed_value<int>*>(v) != nullptr) {
        bool ok = AllDigits(word, word.rfind('-', 0) == 0 || word.rfind('+', 0) == 0 ? 1 : 0);
        if (ok) {
          try {
            const long long x = std::stoll(word);
            ok = x >= std::numeric_limits<int>::min() && x <= std::numeric_limits<int>::max();
          } catch (const std::exception&) {
            ok = false;
          }
        }
        if (!ok) {
          throw UsageError(name + " must be a whole number from " + std::to_string(std::numeric_limits<int>::min()) +
                           " to " + std::to_string(std::numeric_limits<int>::max()) + ", not '" + word + "'");
        }
      } else if (dynamic_cast<const po::typed_value<double>*>(v) != nullptr) {
        bool ok = !word.empty();
        if (ok) {
          try {
            std::size_t used = 0;
            const double x = std::stod(word, &used);
            ok = used == word.size() && std::isfinite(x);
          } catch (const std::exception&) {  // out of range (1e999) or not a number
            ok = false;
          }
        }
        if (!ok) throw UsageError(name + " must be a finite number, not '" + word + "'");
      }
    }
  }
}

}  // namespace

bool ParseCommandLine(const std::vector<std::string>& args, const po::options_description& desc,
                      const std::vector<std::string>& positional, po::variables_map& vm,
                      std::ostream& out) {
  po::options_description all;
  all.add(desc);
  all.add_options()("help,h", "show this help");
  po::positional_options_description pos;
  for (const auto& name : positional) {
    // "name*": every remaining bare argument (a list option, e.g. vodoe compare's files).
    if (!name.empty() && name.back() == '*') {
      pos.add(name.substr(0, name.size() - 1).c_str(), -1);
    } else {
      pos.add(name.c_str(), 1);
    }
  }
  try {
    const po::parsed_options parsed = po::command_line_parser(args).options(all).positional(pos).run();
    CheckNumberWords(parsed, all);
    po::store(parsed, vm);
    if (vm.count("help")) {
      out << all << "\n";
      return false;
    }
    po::notify(vm);
  } catch (const po::error& e) {
    throw UsageError(e.what());
  }
  return true;
}

void AddFormatOption(po::options_description& desc, const std::vector<std::string>& choices) {
  std::string help = "output format:";
  for (const auto& c : choices) help += " " + c;
  desc.add_options()("format", po::value<std::string>()->default_value(choices.front()), help.c_str());
}

OutputFormat ParseFormat(const po::variables_map& vm, const std::vector<std::string>& choices) {
  const std::string value = vm["format"].as<std::string>();
  bool allowed = false;
  for (const auto& c : choices) allowed = allowed || c == value;
  if (!allowed) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    throw UsageError("--format '" + value + "' is not one of: " + list);
  }
  if (value == "json") return OutputFormat::kJson;
  if (value == "csv") return OutputFormat::kCsv;
  return OutputFormat::kTable;
}

std::string ScenarioArgument(const po::variables_map& vm) {
  if (vm.count("scenario") == 0 || vm["scenario"].defaulted()) return "embedded:thesis";
  const std::string path = vm["scenario"].as<std::string>();
  if (path.empty()) {
    throw UsageError("the scenario path is empty (''); give a YAML file or embedded:NAME, or leave the argument out "
                     "for the embedded thesis scenario");
  }
  return path;
}

std::optional<estimation::TermSelectionRule> ParseSelectionRule(const std::string& text) {
  if (text.empty()) return std::nullopt;
  estimation::TermSelectionRule rule;
  try {
    if (text.rfind("p<", 0) == 0) {
      rule.kind = estimation::TermSelectionRule::Kind::kPValueBelow;
      rule.alpha = std::stod(text.substr(2));
    } else if (text.rfind("top", 0) == 0) {
      rule.kind = estimation::TermSelectionRule::Kind::kLargestF;
      rule.count = std::stoi(text.substr(3));
    } else {
      throw std::invalid_argument("");
    }
    estimation::ValidateRule(rule);
  } catch (const std::exception&) {
    throw UsageError("--select '" + text + "' is not a rule; use p<ALPHA (e.g. p<0.05) or topK (e.g. top2)");
  }
  return rule;
}

}  // namespace vodoe::cli
