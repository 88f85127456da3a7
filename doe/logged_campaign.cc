#include "doe/logged_campaign.h"

#include <cmath>
#include <map>
#include <sstream>

#include "doe/campaign_runner.h"
#include "doe/flight_analysis.h"
#include "doe/flight_log.h"
#include "estimation/ingest/time_association.h"

namespace vodoe::doe {
namespace {

std::string Number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string FlightLabel(const ManifestFlight& f) { return "Flight '" + f.name + "' (" + f.where + ")"; }

// The fewest associated samples a flight may have: the Allan fit needs several octaves and the
// identification block rows; AnalyzeAxisNoise reports its own, larger, need.
constexpr Eigen::Index kMinimumSamples = 16;

}  // namespace

IngestedFlight IngestFlight(const Manifest& manifest, const ManifestFlight& flight) {
  const IngestSpec& spec = manifest.ingest;
  IngestedFlight f;
  f.name = flight.name;
  f.vo_path = flight.vo_path;
  f.mocap_path = flight.mocap_path;
  f.time_offset = flight.time_offset;
  const PoseLogOptions log_options{.format = spec.format, .columns = spec.columns};
  PoseLog vo, mocap;
  try {
    vo = ReadPoseLog(flight.vo_path, log_options);
    mocap = ReadPoseLog(flight.mocap_path, log_options);
  } catch (const LogFormatError& e) {
    throw LoggedFlightError(FlightLabel(flight) + ": " + e.what());
  }
  f.vo_rows = vo.t.size();
  f.mocap_rows = mocap.t.size();

  estimation::AssociationOptions association = spec.association;
  association.time_offset = flight.time_offset;
  estimation::Association a;
  try {
    a = estimation::AssociateTimes(vo.t, mocap.t, mocap.position, association);
  } catch (const std::invalid_argument& e) {
    throw LoggedFlightError(FlightLabel(flight) + ": associating " + flight.vo_path + " with " + flight.mocap_path +
                            " failed: " + e.what());
  }
  f.associated = a.Kept();
  f.dropped_outside = a.dropped_outside;
  f.dropped_in_gap = a.dropped_in_gap;
  f.dropped_unmatched = a.dropped_unmatched;
  f.largest_mocap_interval = a.largest_mocap_interval;
  if (a.Kept() < kMinimumSamples) {
    throw LoggedFlightError(
        FlightLabel(flight) + ": only " + std::to_string(a.Kept()) + " of the " + std::to_string(vo.t.size()) +
        " VO samples of " + flight.vo_path + " could be associated with " + flight.mocap_path + " (VO times " +
        Number(vo.t[0] + flight.time_offset) + " … " + Number(vo.t[vo.t.size() - 1] + flight.time_offset) +
        " s with the offset " + Number(flight.time_offset) + " s, MOCAP times " + Number(mocap.t[0]) + " … " +
        Number(mocap.t[mocap.t.size() - 1]) + " s; " + std::to_string(a.dropped_outside) + " outside the MOCAP span, " +
        std::to_string(a.dropped_in_gap) + " in MOCAP gaps, " + std::to_string(a.dropped_unmatched) +
        " without a partner); check the time_offset, the time unit (seconds) and that the logs belong together.");
  }
  Eigen::MatrixX3d vo_kept(a.Kept(), 3);
  for (Eigen::Index k = 0; k < a.Kept(); ++k) vo_kept.row(k) = vo.position.row(a.vo_index[static_cast<std::size_t>(k)]);

  try {
    f.alignment = estimation::AlignPointSets(vo_kept, a.mocap, spec.alignment);
  } catch (const std::invalid_argument& e) {
    throw LoggedFlightError(FlightLabel(flight) + ": the " + estimation::AlignmentKindName(spec.alignment) +
                            " alignment of " + flight.vo_path + " onto " + flight.mocap_path + " failed: " + e.what());
  }
  f.vo_index = a.vo_index;
  f.t = a.t;
  f.vo = f.alignment.Apply(vo_kept);
  f.mocap = a.mocap;
  f.error = f.vo - f.mocap;

  try {
    f.timing = estimation::MeasureSampleTiming(f.t);
  } catch (const std::invalid_argument& e) {
    throw LoggedFlightError(FlightLabel(flight) + ": the VO times of " + flight.vo_path + ": " + e.what());
  }
  f.resampled = estimation::ShouldResample(f.timing, spec.resample, spec.resample_tolerance);
  if (f.resampled) {
    Eigen::MatrixXd both(f.t.size(), 6);
    both << f.vo, f.error;
    const estimation::UniformSeries u = estimation::ResampleUniform(f.t, both, f.timing.median_rate_hz);
    f.rate_hz = u.rate_hz;
    f.analysed_t = u.t;
    f.analysed_vo = u.values.leftCols(3);
    f.analysed_error = u.values.rightCols(3);
  } else {
    f.rate_hz = f.timing.mean_rate_hz;  // thesis eq. 1.3
    f.analysed_t = f.t;
    f.analysed_vo = f.vo;
    f.analysed_error = f.error;
  }
  return f;
}

Design LoggedDesign(const Manifest& manifest) {
  Design d;
  d.factors = manifest.factors;
  int cells = 1;
  for (const Factor& factor : manifest.factors) cells *= factor.LevelCount();
  d.design_points = cells;
  std::map<int, int> seen;  // design point -> flights so far
  for (std::size_t i = 0; i < manifest.flights.size(); ++i) {
    const ManifestFlight& flight = manifest.flights[i];
    DesignRun run;
    run.run = static_cast<int>(i) + 1;
    run.std_order = run.run;
    run.order = run.run;
    run.block = 1;
    int stride = 1;
    run.design_point = 0;
    for (std::size_t j = 0; j < manifest.factors.size(); ++j) {
      const Factor& factor = manifest.factors[j];
      const int level = flight.level_index[j];
      run.design_point += level * stride;
      stride *= factor.LevelCount();
      FactorSetting s;
      s.level_index = level;
      s.value = factor.IsQuantitative() ? factor.values[static_cast<std::size_t>(level)] : std::nan("");
      s.label = factor.labels[static_cast<std::size_t>(level)];
      run.levels.push_back(s);
    }
    run.replicate = seen[run.design_point]++;
    d.runs.push_back(run);
  }
  return d;
}

Scenario LoggedScenario(const Manifest& manifest) {
  Scenario s;
  s.name = manifest.name;
  s.description = manifest.description;
  s.source = manifest.source;
  s.text = manifest.text;
  s.factors = manifest.factors;
  s.analysis = manifest.analysis;
  return s;
}

LoggedCampaign AnalyzeLoggedCampaignDetailed(const Manifest& manifest) {
  const Design design = LoggedDesign(manifest);
  const Scenario scenario = LoggedScenario(manifest);
  LoggedCampaign c;
  for (std::size_t i = 0; i < manifest.flights.size(); ++i) {
    const ManifestFlight& flight = manifest.flights[i];
    IngestedFlight in = IngestFlight(manifest, flight);
    FlightResult r;
    r.campaign = 0;
    r.run = design.runs[i].run;
    r.design_point = design.runs[i].design_point;
    r.replicate = design.runs[i].replicate;
    r.status = "logged";
    r.duration = in.analysed_t[in.analysed_t.size() - 1] - in.analysed_t[0];
    r.tracking_rms = std::nan("");
    r.vo_samples = static_cast<int>(in.analysed_t.size());
    for (int axis = 0; axis < kAxes; ++axis) {
      try {
        r.noise[axis] = AnalyzeAxisNoise(in.analysed_error.col(axis), in.rate_hz, manifest.analysis);
      } catch (const std::exception& e) {
        throw LoggedFlightError(FlightLabel(flight) + ": the Allan analysis of axis " + kAxisNames[axis] +
                                " of the VO error (" + flight.vo_path + " − " + flight.mocap_path + ", " +
                                std::to_string(r.vo_samples) + " samples at " + Number(in.rate_hz) +
                                " Hz) failed: " + e.what());
      }
    }
    r.ident = IdentifyFlightModel(in.analysed_vo, in.analysed_error, manifest.analysis);
    c.results.flights.push_back(std::move(r));
    c.flights.push_back(std::move(in));
  }
  CampaignResults& res = c.results;
  res.scenario_name = manifest.name;
  res.scenario_text = manifest.text;
  res.seed = 0;  // no random stream was drawn
  res.design = design;
  res.campaigns = 1;
  res.noise_model = manifest.analysis.noise_model;
  res.anova_model = ResolveAnovaModel(scenario, design);
  res.shard_index = 0;
  res.shard_count = 1;
  res.anova = AnalyzeCampaigns(scenario, design, res.flights);
  return c;
}

CampaignResults AnalyzeLoggedCampaign(const Manifest& manifest) {
  return AnalyzeLoggedCampaignDetailed(manifest).results;
}

}  // namespace vodoe::doe
