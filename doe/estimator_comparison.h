// A comparison of VO estimators on the same sequences — `vodoe compare A.h5 B.h5 …`: each results
// file is one estimator's `vodoe analyze` of a manifest whose flights are the sequences (the same
// flight names in every file), and the comparison is a table per metric, sequences × estimators,
// with the mean over the sequences each estimator has and, per sequence, the best (smallest)
// estimator — the table a VO paper prints (evo_res, rpg's analyze_trajectories tables).
//
//   EstimatorComparison c = CompareEstimators({{"orb", ReadCampaignHdf5("orb/results.h5")},
//                                             {"vins", ReadCampaignHdf5("vins/results.h5")}},
//                                            {"ate_rmse", "rot_ape_rmse"});
//   c.metrics[0].values[s][e];   // metric 0 of sequence s for estimator e (NaN: missing)
//
// The metrics are the per-flight quantities of doe/pooled_flights.h (PoolFlights of one flight):
// ate_rmse, rot_ape_rmse, sim3_scale, interpolated_fraction, rpe_trans_mean[L=…], rpe_rot_mean[L=…],
// evo_rpe_rmse[…], and every noise term and characteristic (N_x, …). The sequences are the union
// of the files' flight names, in the order they first appear.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "doe/campaign_result.h"

namespace vodoe::doe {

struct ComparedMetric {
  std::string name, unit;
  // values[s][e]: sequence s, estimator e; NaN where the estimator lacks the sequence or the figure.
  std::vector<std::vector<double>> values;
  std::vector<double> mean;            // per estimator, over the sequences it has the figure for
  std::vector<int> sequences_with;     // per estimator, how many
  std::vector<int> best;               // per sequence, the estimator with the smallest value (sim3_scale:
                                       // nearest 1; the first of equals; −1: none)
};

struct EstimatorComparison {
  std::vector<std::string> estimators;  // labels, in the order given
  std::vector<std::string> sequences;
  std::vector<ComparedMetric> metrics;  // in the order asked for
};

// Throws std::invalid_argument for no estimator, a repeated label, a results file whose flights
// are not logged ones ("run" results have no trajectory error), or a metric no flight has (naming
// the metric and the ones available).
EstimatorComparison CompareEstimators(const std::vector<std::pair<std::string, CampaignResults>>& estimators,
                                      const std::vector<std::string>& metrics);

}  // namespace vodoe::doe
