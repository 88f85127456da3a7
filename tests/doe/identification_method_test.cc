// Tests of the identification-method interface the runner calls (doe/identification_method.h):
// a registered C++ method that wraps PO-MOESP and leaves the checks to the runner gives every
// number of the built-in po-moesp bit for bit (so the generic description of a model is the
// built-in one); a user's method that throws, returns wrong sizes or NaN fails its flight's
// identification with one note line naming the flight, never the run; the `methods:` entries of
// external commands parse and are refused with whole sentences; and the child process runner
// keeps its time limit and kills the whole process group.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "doe/builtin_identification_methods.h"
#include "doe/campaign_runner.h"
#include "doe/child_process.h"
#include "doe/identification_method_registry.h"
#include "doe/scenario.h"
#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

// PO-MOESP through the interface without its own checks: the runner computes them.
class WrappedPoMoesp : public IdentificationMethod {
 public:
  IdentifiedModel Identify(const IdentificationSeries& s) const override {
    IdentifiedModel m = SubspaceIdentificationMethod(estimation::SubspaceMethod::kPoMoesp).Identify(s);
    m.checks.reset();
    return m;
  }
};

// A method that fails in one of the ways a user's code can.
class BrokenMethod : public IdentificationMethod {
 public:
  explicit BrokenMethod(std::string how) : how_(std::move(how)) {}
  IdentifiedModel Identify(const IdentificationSeries& s) const override {
    if (how_ == "throws") throw std::runtime_error("no model today");
    IdentifiedModel m = SubspaceIdentificationMethod(estimation::SubspaceMethod::kPoMoesp).Identify(s);
    if (how_ == "wrong-size") m.B = m.B.leftCols(2).eval();
    if (how_ == "nan") m.A(1, 2) = std::nan("");
    return m;
  }

 private:
  std::string how_;
};

void RegisterTestMethods() {
  static std::once_flag once;
  std::call_once(once, [] {
    RegisterIdentificationMethod("wrapped-po-moesp", [](const IdentMethodSpec&, const IdentificationContext&) {
      return std::make_unique<WrappedPoMoesp>();
    });
    for (const std::string how : {"throws", "wrong-size", "nan"}) {
      RegisterIdentificationMethod(how, [how](const IdentMethodSpec&, const IdentificationContext&) {
        return std::make_unique<BrokenMethod>(how);
      });
    }
  });
}

std::string StateSpaceScenario(const std::string& methods) {
  return "name: ss\n"
         "seed: 11\n"
         "factors:\n"
         "  - {name: height, unit: m, levels: [1, 2]}\n"
         "  - {name: tav, unit: rad/s, levels: [0.4, 0.6]}\n"
         "design: {type: full}\n"
         "flight:\n"
         "  physics_rate: 250\n"
         "  trajectory: {laps: 2, hover_time: 0.5, ground_time: 0.5, line_length: 0.5, climb_speed: 1.0,\n"
         "               cruise_speed: 1.0, ramp_time: 1.5}\n"
         "error_model:\n"
         "  components: [state_space]\n"
         "  state_space: {source: thesis, variable: tav, input: vo_position, innovation_std: [0.002, 0.002, 0.002]}\n"
         "analysis:\n"
         "  ident: {methods: " + methods + ", inputs: [vo_position, true_position]}\n";
}

void ExpectSameMatrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  for (Eigen::Index i = 0; i < a.size(); ++i) EXPECT_EQ(a.data()[i], b.data()[i]) << what << " element " << i;
}

template <typename T>
void ExpectSameArray(const T& a, const T& b, const std::string& what) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(b[i])) {
      EXPECT_TRUE(std::isnan(a[i])) << what << " " << i;
    } else {
      EXPECT_EQ(a[i], b[i]) << what << " " << i;
    }
  }
}

TEST(IdentificationMethodInterface, RegisteredMethodLeavingTheChecksToTheRunnerEqualsTheBuiltInBitForBit) {
  RegisterTestMethods();
  const Scenario s = LoadScenarioText(StateSpaceScenario("[po-moesp, wrapped-po-moesp]"), "ss.yaml");
  const Design d = BuildScenarioDesign(s);
  for (int run = 0; run < 2; ++run) {
    const FlightResult f = SimulateAndAnalyze(s, d, {.campaign = 0, .run_index = run});
    ASSERT_EQ(f.ident_variants.size(), 4u);
    EXPECT_TRUE(f.notes.empty()) << f.notes;
    for (std::size_t input = 0; input < 2; ++input) {
      const IdentVariant& builtin = f.ident_variants[input];
      const IdentVariant& wrapped = f.ident_variants[2 + input];
      const std::string what = wrapped.method + "." + wrapped.input + " run " + std::to_string(run);
      EXPECT_EQ(wrapped.method, "wrapped-po-moesp");
      ASSERT_TRUE(builtin.ident.ok) << builtin.ident.error;
      ASSERT_TRUE(wrapped.ident.ok) << wrapped.ident.error;
      ExpectSameMatrix(wrapped.ident.A, builtin.ident.A, what + " A");
      ExpectSameMatrix(wrapped.ident.K, builtin.ident.K, what + " K");
      ExpectSameMatrix(wrapped.ident.innovation_cov, builtin.ident.innovation_cov, what + " Σe");
      ExpectSameArray(wrapped.ident.innovation_cov_ratio, builtin.ident.innovation_cov_ratio, what + " ratio");
      ExpectSameArray(wrapped.ident.ljung_box_p, builtin.ident.ljung_box_p, what + " Ljung-Box p");
      ExpectSameArray(wrapped.ident.input_correlation_p, builtin.ident.input_correlation_p, what + " input p");
      ExpectSameArray(wrapped.ident.predictor_abs_mean, builtin.ident.predictor_abs_mean, what + " E_abs");
      EXPECT_EQ(wrapped.ident.noise_consistent, builtin.ident.noise_consistent) << what;
      ExpectSameArray(std::vector<double>{wrapped.rel_h2_error, wrapped.rel_h2_noise_error, wrapped.rel_freq_error},
                      std::vector<double>{builtin.rel_h2_error, builtin.rel_h2_noise_error, builtin.rel_freq_error},
                      what + " relative errors");
      EXPECT_EQ(wrapped.eig_abs, builtin.eig_abs) << what;
    }
  }
}

TEST(IdentificationMethodInterface, AFailingUserMethodFailsItsFlightWithOneNoteLineAndNothingElse) {
  RegisterTestMethods();
  const Scenario s = LoadScenarioText(StateSpaceScenario("[po-moesp, throws, wrong-size, nan]"), "ss.yaml");
  const Design d = BuildScenarioDesign(s);
  const FlightResult f = SimulateAndAnalyze(s, d, {.campaign = 0, .run_index = 0});
  ASSERT_EQ(f.ident_variants.size(), 8u);
  EXPECT_TRUE(f.ident_variants[0].ident.ok);
  EXPECT_TRUE(f.ident.ok);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"throws", "no model today"},
      {"wrong-size", "the identified B is 3 x 2; it must be 3 x 3 (states x inputs)"},
      {"nan", "the identified A holds nan at row 1, column 2 (0-based); every value must be finite"}};
  std::istringstream notes(f.notes);
  std::vector<std::string> lines;
  for (std::string line; std::getline(notes, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 6u) << f.notes;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    for (std::size_t input = 0; input < 2; ++input) {
      const IdentVariant& v = f.ident_variants[2 + 2 * k + input];
      EXPECT_EQ(v.method, expected[k].first);
      EXPECT_FALSE(v.ident.ok);
      EXPECT_EQ(v.ident.error, expected[k].second);
      EXPECT_FALSE(v.truth_known);
      EXPECT_EQ(lines[2 * k + input], "c0-r1: the identification " + v.method + "." + v.input + " failed: " + expected[k].second);
    }
  }
}

AnalysisSpec Parse(const std::string& yaml) {
  const YAML::Node root = ParseYaml(yaml, "user.yaml");
  return ParseAnalysisSpec(YamlReader(root["analysis"], "analysis", "user.yaml"));
}

TEST(IdentificationMethodSpecs, ExternalEntriesParseAndNameThemselvesInTheDescription) {
  const AnalysisSpec a = Parse(
      "analysis:\n  ident:\n    methods: [po-moesp, {name: mine, command: [python3, my ident.py, \"{in}\", \"{out}\"], "
      "order: 2, timeout: 5}]\n");
  ASSERT_EQ(a.ident.methods.size(), 2u);
  EXPECT_EQ(a.ident.method, estimation::SubspaceMethod::kPoMoesp);
  const IdentMethodSpec& m = a.ident.methods[1];
  EXPECT_EQ(m.name, "mine");
  EXPECT_EQ(m.command, (std::vector<std::string>{"python3", "my ident.py", "{in}", "{out}"}));
  EXPECT_EQ(m.order, 2);
  EXPECT_EQ(m.timeout, 5.0);
  EXPECT_NE(DescribeAnalysis(a).find(
                " ident.methods=po-moesp,mine{order=2;command=[\"python3\",\"my ident.py\",\"{in}\",\"{out}\"];timeout=5}"),
            std::string::npos)
      << DescribeAnalysis(a);
  // An external method may be the primary one; the logged-flight method stays po-moesp.
  const AnalysisSpec primary = Parse("analysis:\n  ident: {methods: [{name: mine, command: [./x]}]}\n");
  EXPECT_EQ(primary.ident.methods.front().name, "mine");
  EXPECT_NE(DescribeAnalysis(primary).find(" ident.methods=mine{order=-1;command=[\"./x\"];timeout=60}"), std::string::npos)
      << DescribeAnalysis(primary);
}

TEST(IdentificationMethodSpecs, BadEntriesAreOneSentenceNamingTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[po-moesp, mine]", "analysis.ident.methods[1]: expected moesp, po-moesp, indirect-po-moesp, a registered C++ method"},
      {"[{name: mine, command: python3 x.py}]", "analysis.ident.methods[0].command: expected a list [program, argument, …]"},
      {"[{name: mine, command: [x], colour: red}]", "colour"},
      {"[{name: mine, command: []}]", "analysis.ident.methods[0].command: expected at least the program to run"},
      {"[{name: mine, command: [x], timeout: 0}]", "analysis.ident.methods[0].timeout: must be a positive number of seconds"},
      {"[{name: po-moesp, command: [x]}]", "'po-moesp' is a built-in method and cannot name a command"},
      {"[{name: my.method, command: [x]}]", "may hold only letters, digits, '-' and '_'"},
      {"[{name: a, command: [x]}, {name: a, command: [y]}]", "lists a twice"},
      {"[{command: [x]}]", "the required key 'name' is missing"},
  };
  for (const auto& [methods, message] : cases) {
    SCOPED_TRACE(methods);
    try {
      Parse("analysis:\n  ident: {methods: " + methods + "}\n");
      ADD_FAILURE() << "accepted";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("user.yaml:"), std::string::npos) << e.what();
    }
  }
}

TEST(IdentificationMethodRegistry, RefusesBuiltInTakenAndMalformedNames) {
  RegisterTestMethods();
  const auto factory = [](const IdentMethodSpec&, const IdentificationContext&) { return std::make_unique<WrappedPoMoesp>(); };
  EXPECT_THROW(RegisterIdentificationMethod("po-moesp", factory), std::invalid_argument);
  EXPECT_THROW(RegisterIdentificationMethod("wrapped-po-moesp", factory), std::invalid_argument);
  EXPECT_THROW(RegisterIdentificationMethod("a/b", factory), std::invalid_argument);
  EXPECT_TRUE(IsRegisteredIdentificationMethod("wrapped-po-moesp"));
  EXPECT_FALSE(IsRegisteredIdentificationMethod("never-registered"));
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ChildProcess, ReportsTheExitStatusAndPassesTheEnvironment) {
  const std::string out = ::testing::TempDir() + "/child_env_" + std::to_string(::getpid()) + ".txt";
  const ChildProcessResult r = RunChildProcess({.argv = {"sh", "-c", "echo \"$VODOE_TEST_VALUE\"; exit 3"},
                                                .stdout_path = out, .timeout_seconds = 10,
                                                .environment = {{"VODOE_TEST_VALUE", "forty-two"}}});
  EXPECT_EQ(r.end, ChildProcessEnd::kExited);
  EXPECT_EQ(r.exit_status, 3);
  EXPECT_EQ(r.Describe(), "exited with status 3");
  EXPECT_EQ(ReadFile(out), "forty-two\n");
  const ChildProcessResult missing = RunChildProcess({.argv = {"/no/such/program"}, .timeout_seconds = 10});
  EXPECT_EQ(missing.end, ChildProcessEnd::kNotStarted);
  EXPECT_NE(missing.Describe().find("could not be started: '/no/such/program': No such file or directory"), std::string::npos)
      << missing.Describe();
}

TEST(ChildProcess, APastItsTimeLimitIsKilledWithEveryProcessOfItsGroup) {
  const std::string pid_file = ::testing::TempDir() + "/child_group_" + std::to_string(::getpid()) + ".txt";
  const auto start = std::chrono::steady_clock::now();
  // The shell starts a grandchild and waits: both must go at the time limit.
  const ChildProcessResult r =
      RunChildProcess({.argv = {"sh", "-c", "sleep 30 & echo $! > '" + pid_file + "'; wait"}, .timeout_seconds = 0.5});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.end, ChildProcessEnd::kTimedOut);
  EXPECT_GE(r.seconds, 0.5);
  EXPECT_LT(seconds, 5.0);
  EXPECT_NE(r.Describe().find("was still running after 0.5"), std::string::npos) << r.Describe();
  const pid_t grandchild = std::atoi(ReadFile(pid_file).c_str());
  ASSERT_GT(grandchild, 0);
  // Killed, it is reaped by init (or is a zombie on the way): no longer running.
  bool running = true;
  for (int i = 0; i < 200 && running; ++i) {
    const std::string stat = ReadFile("/proc/" + std::to_string(grandchild) + "/stat");
    running = !stat.empty() && stat.find(") Z") == std::string::npos;
    if (running) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_FALSE(running) << "the grandchild " << grandchild << " outlived the time limit";
}

}  // namespace
}  // namespace vodoe::doe
