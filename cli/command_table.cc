#include <cctype>
#include <cerrno>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <string_view>
#include <vector>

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

// The length of the UTF-8 sequence that starts with byte `c` (1 for a stray continuation byte).
std::size_t Utf8Length(unsigned char c) { return c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 1; }

// `text` cut after about `keep` bytes, on a character boundary.
std::size_t CutPoint(std::string_view text, std::size_t keep) {
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t next = at + Utf8Length(static_cast<unsigned char>(text[at]));
    if (next > keep) break;
    at = next;
  }
  return at;
}

bool IsWordByte(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || (c & 0x80) != 0; }

// An error message as one line of reasonable length. Line breaks (a quoted file's content)
// become spaces. User content quoted in it — '…' opened after a non-letter and closed before
// one, so that "doesn't" opens nothing — is cut to 200 bytes saying how many more there were,
// so that the rule after a 5 MB value stays on the line; a message still past 2000 bytes (a
// long unquoted list) keeps its first 1500 and last 400 bytes.
std::string OneLine(const std::string& message) {
  constexpr std::size_t kMaxQuoted = 200, kMaxBytes = 2000, kHead = 1500, kTail = 400;
  // Every quote that can close, found once (a scan per opening quote would be quadratic).
  std::vector<std::size_t> closers;
  for (std::size_t k = message.find('\''); k != std::string::npos; k = message.find('\'', k + 1)) {
    if (k + 1 == message.size() || !IsWordByte(message[k + 1])) closers.push_back(k);
  }
  std::size_t next_closer = 0;
  std::string line;
  line.reserve(std::min(message.size(), kMaxBytes + 100));
  for (std::size_t i = 0; i < message.size();) {
    const bool opens = message[i] == '\'' && (i == 0 || !IsWordByte(message[i - 1]));
    while (next_closer < closers.size() && closers[next_closer] <= i) ++next_closer;
    const std::size_t close = opens && next_closer < closers.size() ? closers[next_closer] : std::string::npos;
    // A path is where the error is: kept whole up to PATH_MAX.
    const std::string_view inside = close == std::string::npos ? std::string_view() : std::string_view(message).substr(i + 1, close - i - 1);
    const bool path_like = inside.size() <= 4096 && inside.find('/') != std::string_view::npos &&
                           inside.find_first_of(" \t\n") == std::string_view::npos;
    if (close == std::string::npos || inside.size() <= kMaxQuoted || path_like) {
      line += message[i++];
      continue;
    }
    const std::size_t kept = CutPoint(inside, kMaxQuoted);
    line += '\'';
    line.append(inside.substr(0, kept));
    line += "…' (" + std::to_string(inside.size() - kept) + " more bytes)";
    i = close + 1;
  }
  for (char& ch : line) {
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  if (line.size() > kMaxBytes) {
    const std::size_t head = CutPoint(line, kHead);
    std::size_t tail = line.size() - kTail;
    while (tail < line.size() && (static_cast<unsigned char>(line[tail]) & 0xC0) == 0x80) ++tail;
    line = line.substr(0, head) + " … (" + std::to_string(tail - head) + " more bytes) … " + line.substr(tail);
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
      // The readers refuse non-UTF-8 text where they read it (file, line, column); what still
      // reaches the JSON writer came from somewhere unchecked, e.g. a path on the command line.
      std::string what = e.what();
      const std::size_t close = what.find("] ");
      if (what.rfind("[json.exception.", 0) == 0 && close != std::string::npos) what = what.substr(close + 2);
      if (e.id == 316) {
        err << "vodoe " << c.name << ": error: a text of the output is not UTF-8 and JSON cannot hold it (" << OneLine(what)
            << "); it comes from an argument or a file name: give them as UTF-8\n";
      } else {
        err << "vodoe " << c.name << ": error: the JSON text cannot be read or written: " << OneLine(what) << "\n";
      }
      return 1;
    } catch (const std::exception& e) {
      err << "vodoe " << c.name << ": error: " << OneLine(e.what()) << "\n";
      return 1;
    } catch (...) {
      // Not a std::exception (a library's own type): still one line and exit 1, not std::terminate.
      err << "vodoe " << c.name << ": error: an internal failure of a kind vodoe does not know (not a std::exception); "
          << "please report it with the command line\n";
      return 1;
    }
  }
  err << "vodoe: unknown command '" << args[0] << "'; run 'vodoe --help' for the list\n";
  return 2;
}

}  // namespace vodoe::cli
