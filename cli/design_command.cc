// `vodoe design [SCENARIO] [--format table|csv|json]`: the run sheet of a scenario's design.
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "doe/design.h"
#include "doe/scenario.h"
#include "results/table_export.h"

namespace po = boost::program_options;

namespace vodoe::cli {
namespace {

std::string RomanResolution(int resolution) {
  static const char* const numerals[] = {"", "I", "II", "III", "IV", "V", "VI", "VII", "VIII",
                                         "IX", "X", "XI", "XII", "XIII", "XIV", "XV", "XVI", "XVII"};
  if (resolution >= 0 && resolution < 18) return numerals[resolution];
  return std::to_string(resolution);
}

std::string Describe(const doe::Scenario& s, const doe::Design& d) {
  std::ostringstream out;
  const int k = static_cast<int>(d.factors.size());
  bool two_level = true;
  for (const auto& f : d.factors) two_level = two_level && f.LevelCount() == 2;
  if (d.fraction) {
    out << "2^(" << k << "-" << d.fraction->p << ") fractional factorial, resolution "
        << RomanResolution(d.fraction->resolution);
  } else if (two_level) {
    out << "2^" << k << " full factorial";
  } else {
    out << "full factorial";
    for (int i = 0; i < k; ++i) out << (i ? " x " : " ") << d.factors[static_cast<std::size_t>(i)].LevelCount();
  }
  out << ", " << d.runs.size() << " runs (" << s.design.replicates << " replicate"
      << (s.design.replicates == 1 ? "" : "s");
  if (!s.design.cell_replicates.empty()) {
    out << " by default, " << s.design.cell_replicates.size() << " cell rule" << (s.design.cell_replicates.size() == 1 ? "" : "s");
  }
  if (s.design.center_points > 0) out << ", " << s.design.center_points << " centre point(s) per block";
  out << ")";
  return out.str();
}

nlohmann::json LevelJson(const doe::Factor& f, const doe::FactorSetting& setting) {
  if (f.IsQuantitative()) return setting.value;
  return setting.label;
}

nlohmann::json DesignJson(const doe::Scenario& s, const doe::Design& d) {
  nlohmann::json j;
  j["scenario"] = s.name;
  j["source"] = s.source;
  j["description"] = Describe(s, d);
  nlohmann::json factors = nlohmann::json::array();
  for (std::size_t i = 0; i < d.factors.size(); ++i) {
    const auto& f = d.factors[i];
    nlohmann::json levels = nlohmann::json::array();
    for (int l = 0; l < f.LevelCount(); ++l) {
      if (f.IsQuantitative()) levels.push_back(f.values[static_cast<std::size_t>(l)]);
      else levels.push_back(f.labels[static_cast<std::size_t>(l)]);
    }
    factors.push_back({{"name", f.name}, {"letter", std::string(1, doe::FactorLetter(static_cast<int>(i)))},
                       {"unit", f.unit}, {"kind", f.IsQuantitative() ? "quantitative" : "qualitative"},
                       {"levels", levels}});
  }
  j["factors"] = factors;
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& r : d.runs) {
    nlohmann::json levels = nlohmann::json::object();
    for (std::size_t i = 0; i < d.factors.size(); ++i) levels[d.factors[i].name] = LevelJson(d.factors[i], r.levels[i]);
    runs.push_back({{"run", r.run}, {"std_order", r.std_order}, {"order", r.order}, {"block", r.block},
                    {"design_point", r.design_point}, {"replicate", r.replicate},
                    {"center", r.center}, {"levels", levels}});
  }
  j["runs"] = runs;
  if (d.fraction) {
    j["generators"] = d.fraction->generator_text;
    j["resolution"] = d.fraction->resolution;
    j["defining_relation"] = d.fraction->defining_relation;
    j["wordlength_pattern"] = d.fraction->wordlength_pattern;
    j["aliases"] = d.fraction->aliases;
  } else {
    j["generators"] = nlohmann::json::array();
    j["resolution"] = nullptr;
    j["defining_relation"] = nlohmann::json::array();
    j["wordlength_pattern"] = nlohmann::json::array();
    j["aliases"] = nlohmann::json::object();
  }
  j["block_words"] = d.block_words;
  return j;
}

std::string Header(const doe::Factor& f) { return f.unit.empty() ? f.name : f.name + " [" + f.unit + "]"; }

void PrintTable(const doe::Scenario& s, const doe::Design& d, std::ostream& out) {
  out << "scenario " << (s.name.empty() ? s.source : s.name) << ": " << Describe(s, d) << "\n";
  if (d.fraction) {
    out << "generators: ";
    for (std::size_t i = 0; i < d.fraction->generator_text.size(); ++i) out << (i ? ", " : "") << d.fraction->generator_text[i];
    out << "\ndefining relation: I";
    for (const auto& w : d.fraction->defining_relation) out << " = " << w;
    out << "\nword-length pattern (A3, A4, ...): (";
    for (std::size_t i = 0; i < d.fraction->wordlength_pattern.size(); ++i) out << (i ? ", " : "") << d.fraction->wordlength_pattern[i];
    out << ")\n";
  }
  if (!d.block_words.empty()) {
    out << "confounded with blocks:";
    for (const auto& w : d.block_words) out << " " << w;
    out << "\n";
  }
  std::vector<std::string> head = {"run", "std", "order", "block"};
  for (const auto& f : d.factors) head.push_back(Header(f));
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : d.runs) {
    std::vector<std::string> row = {std::to_string(r.run), std::to_string(r.std_order), std::to_string(r.order),
                                    std::to_string(r.block)};
    for (const auto& l : r.levels) row.push_back(l.label + (l.level_index < 0 ? " (c)" : ""));
    rows.push_back(row);
  }
  std::vector<std::size_t> width(head.size());
  for (std::size_t c = 0; c < head.size(); ++c) {
    width[c] = head[c].size();
    for (const auto& row : rows) width[c] = std::max(width[c], row[c].size());
  }
  for (std::size_t c = 0; c < head.size(); ++c) out << (c ? "  " : "") << std::setw(static_cast<int>(width[c])) << head[c];
  out << "\n";
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "  " : "") << std::setw(static_cast<int>(width[c])) << row[c];
    out << "\n";
  }
  if (d.fraction) {
    out << "aliases (main effects and two-factor interactions):\n";
    for (const auto& [effect, aliases] : d.fraction->aliases) {
      out << "  " << effect << " =";
      for (const auto& a : aliases) out << " " << a;
      out << "\n";
    }
  }
}

// Through export's CSV writer (RFC 4180), so that a level holding a comma, quote or line break
// ("n,o\"x") stays one field.
void PrintCsv(const doe::Design& d, std::ostream& out) {
  results::ExportTable t;
  t.columns = {"run", "std_order", "order", "block", "design_point", "replicate", "center"};
  for (const auto& f : d.factors) t.columns.push_back(f.name);
  for (const auto& r : d.runs) {
    // Run-sheet numbers 1-based, indices 0-based, as in the results file (README, "Files and indices").
    std::vector<results::ExportCell> row = {static_cast<long long>(r.run), static_cast<long long>(r.std_order),
                                            static_cast<long long>(r.order), static_cast<long long>(r.block),
                                            static_cast<long long>(r.design_point),
                                            static_cast<long long>(r.replicate), static_cast<long long>(r.center ? 1 : 0)};
    for (const auto& l : r.levels) row.emplace_back(l.label);
    t.rows.push_back(std::move(row));
  }
  results::WriteTableCsv(t, out);
}

}  // namespace

int RunDesignCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc("vodoe design [SCENARIO] [options]\n"
                               "Prints the run sheet; without SCENARIO, the embedded thesis campaign");
  desc.add_options()("scenario", po::value<std::string>()->default_value(""), "scenario YAML file, or embedded:NAME");
  const std::vector<std::string> formats = {"table", "csv", "json"};
  AddFormatOption(desc, formats);
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {"scenario"}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, formats);
  const doe::Scenario scenario = doe::LoadScenario(ScenarioArgument(vm));
  const doe::Design design = doe::BuildScenarioDesign(scenario);
  switch (format) {
    case OutputFormat::kJson: out << DesignJson(scenario, design).dump(2) << "\n"; break;
    case OutputFormat::kCsv: PrintCsv(design, out); break;
    case OutputFormat::kTable: PrintTable(scenario, design, out); break;
  }
  return 0;
}

}  // namespace vodoe::cli
