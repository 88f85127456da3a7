#include "results/dataset_units.h"

#include <map>

namespace vodoe::results {
namespace {

const DatasetUnits kOne{"1", ""};
const DatasetUnits kText{"n/a", ""};

bool StartsWith(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

// The datasets of one identification (/flights/ident, its models/FLIGHT groups and every
// /flights/ident_variants/METHOD.INPUT) by name.
std::optional<DatasetUnits> IdentUnits(const std::string& name) {
  static const std::map<std::string, DatasetUnits> units = {
      {"ok", kOne},
      {"has_model", kOne},
      {"truth_known", kOne},
      {"order", kOne},
      {"error", kText},
      {"dsigma_B", kOne},
      {"dsigma_B_true", kOne},
      {"sigma_G_max", kOne},
      {"sigma_G_max_true", kOne},
      {"e_max", {"m", ""}},
      {"e_max_true", {"m", ""}},
      {"predictor_abs_mean", {"m", kWorldFrame}},
      {"predictor_abs_std", {"m", kWorldFrame}},
      // x in the state basis the identification chose, u and y in m: A, B, C, K map m to m.
      {"A", kOne},
      {"B", kOne},
      {"C", kOne},
      {"K", kOne},
      {"innovation_cov", {"m^2", kWorldFrame}},
      {"eig_A", kOne},
      {"eig_abs", kOne},
      {"eig_abs_true", kOne},
      {"rel_h2_error", kOne},
      {"rel_h2_noise_error", kOne},
      {"rel_h2_noise_error_generator", kOne},
      {"rel_freq_error", kOne},
      // The noise model's checks: Σe over the residual power and two p-values, per output axis.
      {"innovation_cov_ratio", {"1", kWorldFrame}},
      {"ljung_box_p", {"1", kWorldFrame}},
      {"input_correlation_p", {"1", kWorldFrame}},
      {"noise_consistent", kOne},
  };
  const auto it = units.find(name);
  if (it == units.end()) return std::nullopt;
  return it->second;
}

}  // namespace

std::optional<DatasetUnits> CampaignDatasetUnits(const std::string& path, const std::vector<std::string>& factor_names,
                                                 const std::vector<std::string>& factor_units) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return std::nullopt;
  const std::string group = path.substr(0, slash), name = path.substr(slash + 1);
  auto unit_of_factor = [&](std::size_t i) {
    return i < factor_units.size() && !factor_units[i].empty() ? factor_units[i] : std::string("1");
  };
  // `vodoe run --keep-series`: /series/<flight>/ t (s), vo_position, true_position, vo_error (m).
  if (StartsWith(group, "/series/") && group.find('/', 8) == std::string::npos) {
    if (name == "t") return DatasetUnits{"s", ""};
    if (name == "vo_position" || name == "true_position" || name == "vo_error") return DatasetUnits{"m", kWorldFrame};
    return std::nullopt;
  }
  if (group == "/design") {
    if (name == "factor_names" || name == "factor_units" || name == "factor_kinds" || name == "block_words" ||
        name == "level_label") {
      return kText;
    }
    if (name == "level_value") {
      std::string list;
      for (std::size_t i = 0; i < factor_names.size(); ++i) list += (i ? "," : "") + unit_of_factor(i);
      return DatasetUnits{list.empty() ? "1" : list, ""};
    }
    if (name == "run" || name == "std_order" || name == "order" || name == "block" || name == "design_point" ||
        name == "replicate" || name == "center" || name == "level_index") {
      return kOne;
    }
    return std::nullopt;
  }
  if (group == "/design/fraction") {
    if (name == "generator_text" || name == "defining_relation") return kText;
    if (name == "generator_factor" || name == "generator_base" || name == "generator_sign") return kOne;
    return std::nullopt;
  }
  if (StartsWith(group, "/design/factors/")) {
    const std::string factor = group.substr(std::string("/design/factors/").size());
    if (name == "labels") return kText;
    if (name != "values") return std::nullopt;
    for (std::size_t i = 0; i < factor_names.size(); ++i) {
      if (factor_names[i] == factor) return DatasetUnits{unit_of_factor(i), ""};
    }
    return std::nullopt;
  }
  if (group == "/flights") {
    if (name == "campaign" || name == "run" || name == "design_point" || name == "replicate" || name == "vo_samples" ||
        name == "ate_pairs" || name == "rot_ape_pairs" || name == "sim3_scale" || name == "interpolated_fraction") {
      return kOne;
    }
    if (StartsWith(name, "rot_ape_deg_")) return DatasetUnits{"deg", ""};  // rotation APE statistics
    if (name == "name" || name == "status" || name == "notes") return kText;
    if (name == "duration") return DatasetUnits{"s", ""};
    if (name == "tracking_rms") return DatasetUnits{"m", ""};
    if (StartsWith(name, "ate_")) return DatasetUnits{"m", ""};  // ‖VO − MOCAP‖ statistics
    return std::nullopt;
  }
  if (group == "/flights/rpe") {
    if (name == "length") return DatasetUnits{"m", ""};
    if (name == "pairs") return kOne;
    if (StartsWith(name, "trans_perc_")) return DatasetUnits{"%", ""};
    if (StartsWith(name, "trans_")) return DatasetUnits{"m", ""};
    if (StartsWith(name, "rot_deg_")) return DatasetUnits{"deg", ""};
    return std::nullopt;
  }
  if (group == "/flights/noise") {
    if (name == "fit" || name == "truth" || name == "se") return DatasetUnits{kNoiseTermUnits, kWorldFrame};
    if (name == "model") return DatasetUnits{"n/a", kWorldFrame};
    if (name == "truth_known" || name == "reduced_chi2" || name == "at_bound" || name == "chi2" || name == "dof" ||
        name == "misfit_threshold" || name == "misfit" || name == "se_correlated" || name == "aicc") {
      return DatasetUnits{"1", kWorldFrame};
    }
    return std::nullopt;
  }
  if (group == "/flights/allan") {
    if (name == "tau") return DatasetUnits{"s", ""};
    if (name == "adev" || name == "ci_low" || name == "ci_high") return DatasetUnits{"m", kWorldFrame};
    if (name == "start" || name == "count") return kOne;
    return std::nullopt;
  }
  if (group == "/flights/ident/singular_values") {
    // Of the weighted projection of the outputs (m), normalised by √(columns).
    if (name == "values") return DatasetUnits{"m", ""};
    if (name == "start" || name == "count") return kOne;
    return std::nullopt;
  }
  if (group == "/flights/ident" || StartsWith(group, "/flights/ident/models/") ||
      StartsWith(group, "/flights/ident_variants/")) {
    return IdentUnits(name);
  }
  if (group == "/flights/state_space_truth") {
    if (name == "present" || name == "alone") return kOne;
    if (name == "tav") return DatasetUnits{"rad/s", ""};
    if (name == "generator_input") return kText;
    if (name == "A" || name == "B" || name == "C" || name == "K" || name == "K_min_phase") return kOne;
    if (name == "innovation_cov" || name == "innovation_cov_min_phase") return DatasetUnits{"m^2", kWorldFrame};
    return std::nullopt;
  }
  if (group == "/anova" || StartsWith(group, "/anova_transforms/")) {
    if (name == "response_names" || name == "source_names" || name == "residual_name" || name == "error") return kText;
    if (name == "ss" || name == "ms" || name == "residual_ss" || name == "residual_ms" || name == "total_ss") {
      return DatasetUnits{"response^2", ""};
    }
    if (name == "campaign" || name == "ok" || name == "source_count" || name == "df" || name == "f" || name == "p" ||
        name == "residual_df" || name == "residual_f" || name == "residual_p" || name == "total_df" ||
        name == "lambda") {
      return kOne;
    }
    return std::nullopt;
  }
  return std::nullopt;
}

std::optional<DatasetUnits> FlightFileDatasetUnits(const std::string& path) {
  static const std::map<std::string, DatasetUnits> units = {
      {"vo/t", {"s", ""}},
      {"vo/reference", {"m", kWorldFrame}},
      {"vo/truth", {"m", kWorldFrame}},
      {"vo/position", {"m", kWorldFrame}},
      {"vo/error", {"m", kWorldFrame}},
      {"vo/error_noise", {"m", kWorldFrame}},
      {"vo/error_state_space", {"m", kWorldFrame}},
      {"vo/error_physical", {"m", kWorldFrame}},
      {"vo/yaw", {"rad", kWorldFrame}},  // about the world z axis, unwrapped
      {"mocap/t", {"s", ""}},
      {"mocap/position", {"m", kWorldFrame}},
      {"mocap/attitude", {"1", "body->world"}},  // unit quaternion w, x, y, z
      {"generator/noise_coefficients", {kNoiseTermUnits, kWorldFrame}},
      {"generator/policy_adjustments", {"n/a", ""}},
  };
  if (const auto it = units.find(path); it != units.end()) return it->second;
  for (const std::string prefix : {"generator/state_space/", "generator/state_space/seen_from_vo_position/",
                                   "generator/state_space/seen_from_true_position/"}) {
    if (!StartsWith(path, prefix)) continue;
    const std::string name = path.substr(prefix.size());
    if (name == "A" || name == "B" || name == "C" || name == "K" || name == "K_min_phase") return kOne;
    if (name == "innovation_covariance" || name == "innovation_covariance_min_phase") {
      return DatasetUnits{"m^2", kWorldFrame};
    }
  }
  return std::nullopt;
}

std::optional<DatasetUnits> IdentInputDatasetUnits(const std::string& name, const std::string& u_units,
                                                   const std::string& y_units,
                                                   const std::vector<std::string>& level_units) {
  if (name == "u") return DatasetUnits{u_units, kWorldFrame};
  if (name == "y") return DatasetUnits{y_units, kWorldFrame};
  if (name == "true_position") return DatasetUnits{"m", kWorldFrame};
  if (name == "t") return DatasetUnits{"s", ""};
  if (name == "rate") return DatasetUnits{"Hz", ""};
  if (name == "order") return kOne;
  if (name == "level_values") {
    std::string list;
    for (std::size_t i = 0; i < level_units.size(); ++i) list += (i ? "," : "") + (level_units[i].empty() ? std::string("1") : level_units[i]);
    return DatasetUnits{list.empty() ? "1" : list, ""};
  }
  return std::nullopt;
}

}  // namespace vodoe::results
