// The campaign runner: simulates every flight of a campaign run — `campaigns` Monte Carlo
// replicates of the scenario's run sheet — and analyses each one as the thesis did (Allan
// variance and noise-term fit per axis, PO-MOESP innovation model, its characteristics and
// Kalman predictor), then the ANOVA of every response over the runs of each campaign.
// A composition of parts that each stand alone: CampaignFlightSpec (MakeFlightSpec with the
// campaign's stream key) → sim::SimulateFlight → AnalyzeFlight (doe/flight_analysis.h) →
// AnalyzeCampaigns. Persistence is the caller's: it receives every finished flight through
// `on_flight_done` (the CLI appends it to the journal) and passes the flights it already has
// through `done`, which are not flown again.
//
//   CampaignRunOptions run{.campaigns = 100, .threads = 2};
//   std::vector<FlightResult> flights = RunFlights(scenario, design, run, {}, nullptr);
//   std::vector<CampaignAnova> anova = AnalyzeCampaigns(scenario, design, flights);
//
// Stream keys: the flight of campaign c and run sheet entry r (design point p, replicate q of
// the cell) is keyed (seed, p, c · stride + q), stride = CampaignReplicateStride(design) — the
// design's replicates per cell — so that campaign 0 is exactly `vodoe simulate --run r` and the
// campaigns never share a stream.
//
// Reproducibility: a flight is a pure function of (scenario, seed, campaign, run), flights are
// returned sorted by (campaign, run), and the ANOVA is computed in that order afterwards, so the
// results are bit-identical for any thread count, shard split or rank count.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "doe/campaign_result.h"
#include "doe/design.h"
#include "doe/flight_reuse.h"
#include "doe/identification_method.h"
#include "doe/scenario.h"
#include "estimation/linear_model/anova.h"
#include "sim/flight_simulator.h"

namespace vodoe::doe {

struct CampaignRunOptions {
  // Monte Carlo replicates of the whole campaign (each flies every run of the run sheet).
  int campaigns = 1;
  // OpenMP threads over flights; 0 = the OpenMP default. Does not change any result.
  int threads = 0;
  // Fly only the flights i (in (campaign, run) order) with i % shard_count == shard_index
  // (0-based here; the CLI's --shard I/N is 1-based).
  int shard_index = 0;
  int shard_count = 1;
  // The folder of external identification methods' files (doe/identification_method_registry.h,
  // IdentificationContext::work_dir); empty: a temporary folder. Does not change any result.
  std::string ident_work_dir;
};

// One unit of work: campaign c (0-based), run sheet index (0-based into design.runs).
struct FlightUnit {
  int campaign = 0;
  int run_index = 0;
};

// The units of this shard, in canonical (campaign, run) order. Throws std::invalid_argument
// for campaigns < 1 or a shard outside 0 <= index < count.
std::vector<FlightUnit> CampaignUnits(const Design& design, const CampaignRunOptions& options);

// The replicates per cell of the design: 1 + the largest DesignRun::replicate (the design's
// `replicates`, or more for a centre cell with several centre points).
int CampaignReplicateStride(const Design& design);

// The simulator's input of a unit: MakeFlightSpec with key.replicate = campaign · stride +
// run.replicate. Throws std::invalid_argument as MakeFlightSpec does.
sim::FlightSpec CampaignFlightSpec(const Scenario& scenario, const Design& design, const FlightUnit& unit);

// Simulates and analyses one unit. A flight that crashes or an identification that fails is
// recorded in the result (status, ident.ok / ident.error), never thrown: one bad replicate
// must not end a campaign of thousands. Bad input (a spec that cannot be built, a trajectory
// that leaves the arena) throws std::invalid_argument, as it would for every campaign.
// With flight.reuse: cell the path comes from `paths` (RunFlights passes one for the whole run;
// without it the unit's base path is flown here) and the unit draws its own VO error on it.
// The unit's flight record as SimulateAndAnalyze analyses it (no motion-capture series): flown,
// or with flight.reuse: cell its path from `paths` (null: the unit's own base path is flown)
// with the unit's own VO error. `reference` (may be null) is the unit's
// sim::BuildFlightTrajectory, built once per design point. A flight is a pure function of the
// unit, so a unit flown again (the predictor cross-validation) is the flight its results came from.
sim::FlightRecord FlyUnit(const Scenario& scenario, const Design& design, const FlightUnit& unit,
                          SharedFlightPaths* paths = nullptr, const sim::Trajectory* reference = nullptr);

// FlyUnit, then AnalyzeFlight (doe/flight_analysis.h) and the unit's run-sheet labels. `methods`
// (may be null: built for the call) are the run's identification methods
// (MakeIdentificationMethods of scenario.analysis), shared by every unit.
FlightResult SimulateAndAnalyze(const Scenario& scenario, const Design& design, const FlightUnit& unit,
                                SharedFlightPaths* paths = nullptr, const sim::Trajectory* reference = nullptr,
                                const std::vector<std::unique_ptr<IdentificationMethod>>* methods = nullptr);

// The factor levels of run sheet entry `run_index` as the identification methods see them.
std::vector<IdentificationLevel> IdentificationLevelsOf(const Design& design, int run_index);

// Flies every unit of the shard whose (campaign, run) is not in `done` and hands each finished
// flight to `on_flight_done` (may be empty; serialised, never two at once, from the worker
// thread that flew it) without keeping it: what `vodoe run` uses, so that its memory does not
// grow with the campaigns (the callback journals the flight). Checks and errors as RunFlights.
void FlyFlights(const Scenario& scenario, const Design& design, const CampaignRunOptions& options,
                const std::set<std::pair<int, int>>& done,
                const std::function<void(const FlightResult&)>& on_flight_done);

// Every unit of the shard that is not in `done`; returns `done` plus the new flights, sorted.
// `on_flight_done` (may be empty) is called once per new flight, serialised (never two at once),
// from the worker thread that flew it. Every run's spec and trajectory is checked before any
// flight starts. Throws std::invalid_argument for bad options, for a flight held twice in
// `done`, and for bad input; an exception from `on_flight_done` (e.g. a full disk) stops the
// flights not yet started and is rethrown (std::runtime_error) after the running ones end.
std::vector<FlightResult> RunFlights(const Scenario& scenario, const Design& design, const CampaignRunOptions& options,
                                     const std::vector<FlightResult>& done,
                                     const std::function<void(const FlightResult&)>& on_flight_done);

// The terms every campaign ANOVA of this scenario and design uses: "main", "2way" or "full"
// (analysis.anova.model, with auto resolved: 2way when that model can be fitted with error
// degrees of freedom left, else main).
std::string ResolveAnovaModel(const Scenario& scenario, const Design& design);

// The model every campaign ANOVA of this design uses: the run sheet as categorical factors with
// its level labels (as `vodoe design` prints them), the terms `terms` ("main", "2way" or "full",
// e.g. from ResolveAnovaModel) and the scenario's sums-of-squares type. Throws
// std::invalid_argument (from estimation::AnovaModel) when the model cannot be fitted.
estimation::AnovaModel CampaignAnovaModel(const Scenario& scenario, const Design& design, const std::string& terms);

// The Box–Cox λ of every response (ResponseNames order) pooled over the complete campaigns, NaN
// with the reason where none can be taken (a value that is not positive or finite).
struct BoxCoxLambdas {
  std::vector<double> lambda;
  std::vector<std::string> error;
};

// The pooled Box–Cox λ of analysis.anova.transform boxcox, gathered flight by flight (in any
// order) from their responses only — 8 bytes a response a flight — so that a run that analyses
// its campaigns batch by batch can transform every campaign with the λ of the whole run.
class PooledBoxCox {
 public:
  PooledBoxCox(const Scenario& scenario, const Design& design);
  // Throws std::invalid_argument for a flight whose run the run sheet does not have.
  void Add(const FlightResult& flight);
  BoxCoxLambdas Lambdas() const;  // over the campaigns whose every run was added

 private:
  struct Campaign {
    Eigen::MatrixXd values;     // responses × runs (run-sheet order)
    std::vector<bool> present;  // per run
  };
  estimation::NoiseModelKind noise_model_;
  std::size_t responses_;
  std::map<int, Eigen::Index> row_of_run_;
  std::vector<int> cells_;      // the design point of each run
  Eigen::MatrixXd model_matrix_;
  std::map<int, Campaign> campaigns_;
};

// The ANOVA of every response (ResponseNames) over the runs of each campaign whose flights are
// all present, with the terms of ResolveAnovaModel and the scenario's sums-of-squares type; one
// AnovaModel serves every campaign. The factors enter as categorical factors with the run
// sheet's level labels. A response with a missing value (a failed identification or Allan
// analysis), a constant response, or a model that cannot be fitted to the design gives
// ok = false with the reason. Campaigns in increasing order; incomplete ones are skipped.
// `lambdas` (may be null): the Box–Cox λ to transform with under boxcox; null pools them over
// the complete campaigns of `flights` (PooledBoxCox).
std::vector<CampaignAnova> AnalyzeCampaigns(const Scenario& scenario, const Design& design,
                                            const std::vector<FlightResult>& flights,
                                            const BoxCoxLambdas* lambdas = nullptr);

}  // namespace vodoe::doe
