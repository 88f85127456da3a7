#include "cli/options.h"

#include "cli/command.h"

namespace po = boost::program_options;

namespace vodoe::cli {

bool ParseCommandLine(const std::vector<std::string>& args, const po::options_description& desc,
                      const std::vector<std::string>& positional, po::variables_map& vm,
                      std::ostream& out) {
  po::options_description all;
  all.add(desc);
  all.add_options()("help,h", "show this help");
  po::positional_options_description pos;
  for (const auto& name : positional) pos.add(name.c_str(), 1);
  try {
    po::store(po::command_line_parser(args).options(all).positional(pos).run(), vm);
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
