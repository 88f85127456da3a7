#include "cli/null_check_json.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace vodoe::cli {
namespace {

nlohmann::ordered_json Number(double x) { return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr); }

std::string Csv(double x) {
  if (!std::isfinite(x)) return "";
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

}  // namespace

nlohmann::ordered_json NullCheckJson(const doe::NullSourceCheck& c) {
  if (!c.computed) return nullptr;
  return {{"flagged", c.flagged},
          {"cause", doe::NullSourceCauseName(c.cause)},
          {"calibration", {{"analysed", c.centred.analysed}, {"rejected", c.centred.rejected}, {"rate", Number(c.calibration)},
                           {"low", Number(c.calibration_low)}, {"high", Number(c.calibration_high)}}},
          {"artefact", {{"df", c.artefact.df}, {"contrast", Number(c.artefact.contrast)},
                        {"true_contrast", Number(c.artefact.true_contrast)}, {"se", Number(c.artefact.se)},
                        {"z", Number(c.artefact.z)}, {"p", Number(c.artefact.wald_p)}}},
          {"explanation", c.explanation}};
}

const char* NullCheckCsvHeader() {
  return ",null_flagged,null_cause,calibration,calibration_low,calibration_high,artefact_contrast,artefact_true_contrast,"
         "artefact_se,artefact_z";
}

std::string NullCheckCsv(const doe::NullSourceCheck& c) {
  if (!c.computed) return ",,,,,,,,,";
  return "," + std::to_string(c.flagged ? 1 : 0) + "," + doe::NullSourceCauseName(c.cause) + "," + Csv(c.calibration) + "," +
         Csv(c.calibration_low) + "," + Csv(c.calibration_high) + "," + Csv(c.artefact.contrast) + "," +
         Csv(c.artefact.true_contrast) + "," + Csv(c.artefact.se) + "," + Csv(c.artefact.z);
}

}  // namespace vodoe::cli
