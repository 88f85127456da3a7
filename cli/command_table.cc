#include <cerrno>
#include <cstring>
#include <exception>
#include <new>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "results/external_ident_method.h"

namespace vodoe::cli {

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      {"run", "simulate and analyse N Monte Carlo replicates of a campaign: noise fits, models, ANOVAs, report", &RunRunCommand},
      {"design", "print the run sheet of a scenario's design (levels, order, blocks, aliases)",
       &RunDesignCommand},
      {"simulate", "simulate one run of a scenario (or N replicates): truth, MOCAP, VO and its error", &RunSimulateCommand},
      {"anova", "n-way ANOVA table (Type I/II/III) of a response of a factorial CSV", &RunAnovaCommand},
      {"regress", "least-squares model of a response in natural units, by group, with ANOVA term selection", &RunRegressCommand},
      {"allan", "Allan deviation of a rate-type CSV column with confidence intervals and noise-term fit", &RunAllanCommand},
      {"ident", "subspace identification (MOESP / PO-MOESP) of an innovation-form model from CSV columns", &RunIdentCommand},
      {"merge", "merge the results files of the shards of one campaign run and recompute the ANOVAs", &RunMergeCommand},
      {"report", "write the HTML report (tables, gnuplot figures) of a campaign results file", &RunReportCommand},
      {"analyze", "analyse real flight logs (VO + MOCAP, TUM or CSV) listed in a manifest as vodoe run does", &RunAnalyzeCommand},
      {"compare", "compare VO estimators on the same sequences: ATE, rotation APE, RPE per sequence from analyze results", &RunCompareCommand},
      {"power", "power of every ANOVA source against the replicates per cell: Monte Carlo and noncentral F, replicates needed", &RunPowerCommand},
      {"fit", "model the noise terms of a logged campaign per factor (thesis ch. 4) and write the scenario that simulates them", &RunFitCommand},
      {"check", "posterior predictive check: do flights simulated from a scenario look like the logged ones? (Allan band coverage)", &RunCheckCommand},
      {"sweep", "run every variant of a scenario's sweep: section (grid or zip of key paths), summary of power and errors", &RunSweepCommand},
      {"plan", "which campaign to fly next: candidate designs' power, type-I error, fit errors, flight minutes, verdict", &RunPlanCommand},
      {"score", "score models identified offline by any tool (MODELS.json) against the truth of a simulate flight file", &RunScoreCommand},
      {"export", "one table of a results file (runs, anova, bias) as CSV or JSON rows for pandas, R, MATLAB", &RunExportCommand},
  };
  return commands;
}

namespace {

// An error message as one line of reasonable length: line breaks (a quoted file's content) become
// spaces, and a message past 2000 characters (one that quotes a whole 5 MB line) is cut, saying so.
std::string OneLine(const std::string& message) {
  constexpr std::size_t kMaxCharacters = 2000;
  std::string line = message.substr(0, kMaxCharacters);
  for (char& ch : line) {
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  if (message.size() > kMaxCharacters) {
    // Do not cut a UTF-8 sequence in two.
    while (!line.empty() && (static_cast<unsigned char>(line.back()) & 0xC0) == 0x80) line.pop_back();
    if (!line.empty() && (static_cast<unsigned char>(line.back()) & 0x80) != 0) line.pop_back();
    line += " … (" + std::to_string(message.size() - line.size()) + " more characters left out)";
  }
  return line;
}

void PrintHelp(std::ostream& out) {
  out << "vodoe — Monte Carlo simulation and design of experiments for visual-odometry errors\n\n"
         "usage: vodoe COMMAND [options]   (vodoe COMMAND --help for its options)\n\ncommands:\n";
  for (const auto& c : Commands()) {
    out << "  " << c.name << std::string(10 - std::min<std::size_t>(9, std::string(c.name).size()), ' ')
        << c.summary << "\n";
  }
}

}  // namespace

int RunVodoe(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  // `command:` entries of analysis.ident.methods run the user's program (results/external_ident_method.h).
  results::EnableExternalCommandMethods();
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    PrintHelp(args.empty() ? err : out);
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    out << "vodoe " << kVodoeVersion << "\n";
    return 0;
  }
  for (const auto& c : Commands()) {
    if (args[0] != c.name) continue;
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    try {
      const int status = c.run(rest, out);
      // The result on standard output is the command's product: a full disk or closed pipe there
      // (`vodoe export … > /dev/full`) must not end in exit 0 with the output lost.
      errno = 0;
      out.flush();
      if (!out) {
        const int error = errno;
        err << "vodoe " << c.name << ": error: writing the output to standard output failed ("
            << (error != 0 ? std::strerror(error) : "the device is full or was closed") << "); it is incomplete\n";
        return 1;
      }
      return status;
    } catch (const UsageError& e) {
      err << "vodoe " << c.name << ": " << OneLine(e.what()) << " (see 'vodoe " << c.name << " --help')\n";
      return 2;
    } catch (const std::bad_alloc&) {
      err << "vodoe " << c.name << ": error: out of memory: the command needs more memory than this machine gives it; "
          << "run fewer campaigns or replicates, or split the run with --shard I/N\n";
      return 1;
    } catch (const nlohmann::json::exception& e) {
      // nlohmann's messages start "[json.exception.type_error.316] …": keep the sentence only.
      std::string what = e.what();
      const std::size_t close = what.find("] ");
      if (what.rfind("[json.exception.", 0) == 0 && close != std::string::npos) what = what.substr(close + 2);
      err << "vodoe " << c.name << ": error: the JSON text cannot be read or written: " << OneLine(what) << "\n";
      return 1;
    } catch (const std::exception& e) {
      err << "vodoe " << c.name << ": error: " << OneLine(e.what()) << "\n";
      return 1;
    }
  }
  err << "vodoe: unknown command '" << args[0] << "'; run 'vodoe --help' for the list\n";
  return 2;
}

}  // namespace vodoe::cli
