// The results file of a campaign run: every flight's analysis, the truth next to it, and the
// campaign ANOVAs, in one HDF5 file that h5py and MATLAB's h5read read directly (row-major
// datasets, UTF-8 variable-length strings), written beside the target and renamed into place
// so that a killed writer never leaves a half-written results file.
//
//   WriteCampaignHdf5("out/results.h5", results);
//   doe::CampaignResults back = ReadCampaignHdf5("out/results.h5");   // what `vodoe report` reads
//   doe::CampaignResults all = MergeCampaignShards({a, b, c});       // `vodoe merge`
//
// A file that is not a vodoe campaign file, is truncated or lacks a dataset is a
// CampaignFileError naming the path and the object that is wrong.
//
// HDF5 layout (F factors, R runs of the run sheet, N flights, C analysed campaigns, J responses,
// S ANOVA sources; flags are int8 0/1, integers int32, reals float64 with NaN kept):
//   /            attrs format="vodoe-campaign", version=1, scenario_name, scenario_text, seed (uint64),
//                campaigns, noise_model ("nk"|"nkgm"|"nkgmr"), anova_model, shard_index, shard_count,
//                vodoe_version, flight_reuse ("none"|"cell"), flight_reuse_block (stream replicates
//                per shared flight path, 0 = one per design point; files without them: none),
//                flights (= N)
//   /design      attrs design_points; factor_names, factor_units, factor_kinds
//                ("quantitative"|"qualitative") (F); block_words (strings);
//                run, std_order, order, block, design_point, replicate, center (R);
//                level_index, level_value, level_label (R × F: the setting of each factor in each run)
//   /design/factors/NAME   attr index (0-based factor order); labels (strings), values (float64)
//   /design/fraction       (2^(k−p) designs only) attrs k, p, resolution; generator_factor,
//                generator_base (bit mask of base factors), generator_sign (p); generator_text,
//                defining_relation (strings, for reading). On read the whole FractionStructure
//                (aliases, word-length pattern) is rebuilt from the generators by AnalyzeFraction.
//   /flights     one row per flight, sorted by (campaign, run): campaign, run, design_point,
//                replicate, vo_samples (N); status (N strings); duration, tracking_rms (N)
//   /flights     also: name (N strings: the manifest's flight name, "c<campaign>-r<run>" for a
//                simulated flight), notes (N strings, one note a line: what the ingest of a logged
//                flight dropped or warned about); the ATE of a logged flight's aligned VO against its
//                MOCAP in m (estimation/ingest/trajectory_error.h, evo's APE statistics):
//                ate_rmse, ate_mean, ate_median, ate_std, ate_min, ate_max (N, NaN for simulated
//                flights), ate_pairs (N, 0 for simulated flights)
//   /flights/rpe      (only when some flight has an RPE; L = the most lengths of any flight)
//                length (N × L, m, NaN past a flight's own lengths), pairs (N × L), and for the
//                translation error (m), its percentage of the length and the rotation error (deg)
//                trans_S, trans_perc_S, rot_deg_S for S in rmse, mean, median, std, min, max (N × L)
//   /flights/noise    attrs axes="x,y,z", terms="N,K,T_B,Q_B,R"; fit, truth, se (N × 3 × 5);
//                truth_known (N × 3); reduced_chi2 (N × 3)
//   /flights/allan    the overlapping Allan deviation each fit used, ragged (each flight and axis
//                its own τ grid): tau, adev, ci_low, ci_high concatenated (flat), and start,
//                count (N × 3) — in h5py: s, n = g['start'][i, a], g['count'][i, a];
//                g['tau'][s:s+n] is flight i, axis a.
//   /flights/ident    ok (N), error (N strings), order (N); dsigma_B, e_max (N);
//                sigma_G_max, predictor_abs_mean, predictor_abs_std (N × 3);
//                singular_values/ values (flat), start, count (N): ragged like allan.
//                attr layout="stacked" when every flight that has a model has the same shapes:
//                has_model (N); A (N × n × n), B (N × n × m), C (N × p × n), K (N × n × p),
//                innovation_cov (N × p × p), eig_A (N × n × 2: re, im), NaN where has_model is 0.
//                attr layout="per_flight" otherwise: models/FLIGHT (0-based row, zero-padded
//                "000012") with A, B, C, K, innovation_cov (their own shapes) and eig_A (n × 2).
//   /flights/state_space_truth   (when some flight has a state-space error component) present,
//                alone (N: the component is the only one), tav (N), generator_input (N strings);
//                A, B, C, K, innovation_cov (N × 3 × 3, NaN where not present): the generator's
//                matrices at the flight's TAV.
//   /series      (vodoe run --keep-series only) each flight's identification series: FlightSeries below.
//   /flights/ident_variants      (when every flight has the same analysis.ident.methods × inputs)
//                attr variants ("po-moesp.vo_position,…", the primary first); one group per
//                variant METHOD.INPUT with attrs method, input, index: ok, has_model, truth_known
//                (N), error (N strings), order (N), dsigma_B, e_max (N), sigma_G_max,
//                predictor_abs_mean, predictor_abs_std (N × 3); A, B, C, K, innovation_cov
//                (N × rows × cols, NaN-padded to the largest order); the comparison with the
//                truth: eig_abs, eig_abs_true (N × count, NaN-padded), rel_h2_error,
//                rel_h2_noise_error, rel_freq_error, dsigma_B_true, e_max_true (N),
//                sigma_G_max_true (N × 3). The primary variant's singular values and complex
//                eigenvalues are those of /flights/ident.
//   /anova       one entry per analysed campaign: campaign (C); response_names (J),
//                source_names (S); ok (C × J), error (C × J strings); source_count (C × J: how
//                many of source_names the response has, 0 when not analysed); ss, df, ms, f, p
//                (C × J × S, NaN past source_count); residual_name (C × J strings),
//                residual_ss, residual_df, residual_ms, residual_f, residual_p (C × J);
//                total_ss, total_df (C × J: the corrected total; absent in files of before, read as NaN);
//                lambda (C × J: the Box–Cox λ, NaN unless boxcox); attr transform (none|log|boxcox).
//   /anova_transforms   (doe/anova_transforms.h) attr transforms = "none,log,boxcox"; one group per
//                transform with the layout of /anova: the same ANOVAs under each transform.
// has_model is 1 where the identification produced matrices (A is not empty). h5py returns
// the variable-length strings as bytes: f['flights/status'].asstr()[:] gives str.
// Not stored: the bias-instability terms b, f0 of NoiseTerms (neither the generator nor the fit
// has them; read back as 0).
// Size (thesis scenario: ~10 τ per axis, order 3, 30 singular values, two identification
// variants, the ANOVAs under four transforms): about 5.6 kB per flight; 16 000 flights
// (1 000 campaigns) make a 90 MB file. Contiguous,
// uncompressed datasets: at these sizes chunking and gzip would cost more time than they save.
//
// Streaming (what `vodoe run` does, so that its memory does not grow with the campaigns): the
// shapes of every per-flight dataset are gathered first (CampaignFileLayout::Add per flight, as
// the flights finish), then CampaignFileWriter writes the flights in their file order batch by
// batch — each batch a hyperslab of rows of datasets created at their full size — and the
// campaign ANOVAs the same way, a row per campaign. WriteCampaignHdf5 is the same writer with
// every flight and ANOVA at once. The file is written on disk as it goes (HDF5's sec2 driver),
// not built in memory: a full disk is a failed flush reported by name (see results/hdf5_exit.h
// for why the executable turns HDF5's exit cleanup off).
//
//   CampaignFileLayout layout;  for (f : flights) layout.Add(f);
//   CampaignFileWriter file("out/results.h5", header, layout);   // header: no flights needed
//   file.BeginAnovas(anova_layout);
//   file.AddFlights(batch_1); file.AddAnovas(anova_1, transforms_1); …  // in (campaign, run) order
//   file.Finish();                                                // renames the .partial
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "doe/campaign_result.h"

namespace vodoe::results {

class CampaignFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What the streamed writer must know of all the flights before it writes the first: the
// datasets are created at their full size, stacked matrices padded to the largest shape of any
// flight, ragged arrays sized by their total, and optional groups (RPE, state-space truth,
// identification variants, the stacked or per-flight model layout) decided over every flight.
// Add in any order: the result depends only on the set of flights.
struct CampaignFileLayout {
  // Throws CampaignFileError for a flight that cannot be stored (Allan arrays of different lengths).
  void Add(const doe::FlightResult& flight);

  // What Add gathered, read by CampaignFileWriter.
  using Shape = std::pair<std::int64_t, std::int64_t>;
  struct Variant {
    std::string method, input;
    std::vector<Shape> matrices = std::vector<Shape>(5);  // A, B, C, K, innovation_cov: the largest
    std::int64_t eig_abs = 0, eig_abs_true = 0;
  };
  std::size_t flights = 0;
  std::size_t rpe_lengths = 0;                  // the most RPE lengths of any flight (0: no /flights/rpe)
  bool state_space = false;                     // some flight has a state-space component
  std::vector<Shape> state_space_matrices = std::vector<Shape>(5);
  bool variants_differ = false;                 // the flights' method × input lists differ (or one is empty)
  std::vector<Variant> variants;                // the common list, while !variants_differ
  bool stack_differs = false;                   // some models' shapes differ: the per-flight layout
  std::optional<std::vector<Shape>> stack;      // the common A, B, C, K, innovation_cov, eig_A (count × 2)
  std::uint64_t allan_values = 0;               // Σ τ over flights × axes
  std::uint64_t singular_values = 0;            // Σ over flights
};

// The shape of the ANOVA datasets of one group (/anova, /anova_transforms/T) when they are
// streamed: a row per analysed campaign, the responses in order, the source names (the longest
// list of any response; every other is a prefix of it). WriteCampaignHdf5 takes it from the data.
struct AnovaGroupLayout {
  std::size_t campaigns = 0;
  std::vector<std::string> responses, sources;
};
struct CampaignAnovaLayout {
  AnovaGroupLayout anova;                                       // /anova
  std::string transform;                                        // its attr (none|log|boxcox)
  std::vector<std::pair<std::string, AnovaGroupLayout>> transforms;  // /anova_transforms, in order
};

// The results file written flight batch by flight batch (see the header). The constructor
// creates PATH.partial with the root attributes and the design of `header` (its flights and
// ANOVAs are not read); AddFlights writes the next flights of the file's order; the ANOVAs are
// streamed the same way (BeginAnovas once, then AddAnovas for the next campaigns) or given all at
// once to Finish; Finish checks that every flight and campaign of the layouts came, closes and
// renames PATH.partial to PATH. Until Finish succeeds PATH is untouched; a writer destroyed
// before (an exception, a full disk) removes PATH.partial. Every failure is a CampaignFileError naming PATH and what failed
// ("writing 'PATH.partial' failed (No space left on device)").
// The identification series of one flight, as `vodoe run --keep-series` keeps them:
//   /series      attrs format="vodoe-series", version=1, flights (the count)
//   /series/c0-r3   (doe::FlightName) attrs campaign, run, design_point, replicate, rate (Hz);
//                t (T, s: the VO times), vo_position, true_position, vo_error (T × 3, m, world):
//                u is vo_position or true_position (analysis.ident.inputs), y is vo_error.
// In h5py: f["series/c0-r3/vo_error"][()] (T × 3); in MATLAB h5read gives the transpose (3 × T).
struct FlightSeries {
  std::string flight;  // "c0-r3"
  int campaign = 0, run = 0, design_point = 0, replicate = 0;
  double rate_hz = 0.0;
  Eigen::VectorXd t;
  Eigen::MatrixXd vo_position, true_position, vo_error;
};

class CampaignFileWriter {
 public:
  CampaignFileWriter(const std::string& path, const doe::CampaignResults& header, const CampaignFileLayout& layout);
  ~CampaignFileWriter();
  CampaignFileWriter(const CampaignFileWriter&) = delete;
  CampaignFileWriter& operator=(const CampaignFileWriter&) = delete;

  // Throws CampaignFileError for flights out of (campaign, run) order, more flights than the
  // layout holds, or a flight whose shapes the layout did not see.
  void AddFlights(const std::vector<doe::FlightResult>& flights);
  // Streamed ANOVAs: `transforms` holds the layout's transforms in order, each with the same
  // campaigns as `anova`. Throws CampaignFileError for responses or sources that differ from the
  // layout, or more campaigns than it holds.
  void BeginAnovas(const CampaignAnovaLayout& layout);
  void AddAnovas(const std::vector<doe::CampaignAnova>& anova, const std::vector<doe::TransformedAnova>& transforms);
  // The series of one more flight under /series (see FlightSeries), in any order, before Finish.
  // Throws CampaignFileError for a flight added twice or a write that fails.
  void AddSeries(const FlightSeries& series);
  void Finish();  // after BeginAnovas
  // Every ANOVA at once (BeginAnovas with their layout, AddAnovas, Finish()).
  void Finish(const std::vector<doe::CampaignAnova>& anova, const std::string& anova_transform,
              const std::vector<doe::TransformedAnova>& anova_transforms);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Writes PATH.partial and renames it to PATH. Throws CampaignFileError naming the path (a
// directory that does not exist, a disk that is full) or the data that cannot be stored (a
// factor name with '/', ANOVAs whose responses or sources differ between campaigns).
void WriteCampaignHdf5(const std::string& path, const doe::CampaignResults& results);
doe::CampaignResults ReadCampaignHdf5(const std::string& path);

// The union of the flights of shards of one campaign run (same scenario text, seed, campaigns,
// models, shard count and vodoe version; each flight in exactly one shard); the result has
// shard 0 of 1 and no ANOVA, transformed or not (the caller recomputes it, doe::AnalyzeCampaigns). Throws
// CampaignFileError naming the shard that differs, a flight held twice, or the flights that are
// missing (and the shard index that should hold them). `names` (optional, one per shard, e.g.
// the file paths) name the shards in messages; otherwise "shard 1", "shard 2", …. A sweep
// variant's shards pass `sweep_flight_offset`, the global number of the variant's first flight
// (doe::VariantFlightOffsets): a missing flight g is then named by the sweep shard that flies it,
// (offset + g) mod N + 1 (doe/sweep.h), not by the variant's own campaign shard index.
doe::CampaignResults MergeCampaignShards(const std::vector<doe::CampaignResults>& shards,
                                         const std::vector<std::string>& names = {},
                                         std::int64_t sweep_flight_offset = -1);

}  // namespace vodoe::results
