// MODELS.json, the file of models identified offline that `vodoe score` compares with the truth
// of a flight file: one JSON object
//
//   {"format": "vodoe-models", "version": 1,
//    "method": "mine", "input": "vo_position",          (optional: the default of every entry)
//    "models": [
//      {"flight": "c0-r1", "method": "mine", "input": "vo_position",
//       "A": [[…], …], "B": …, "C": …, "K": …, "innovation_cov": …,  "D": …, "x0": […]},
//      {"flight": "c0-r2", "error": "no stable starting gain"},
//      …]}
//
// Each entry is an external method's answer (results/external_ident_method.h: the same keys, so
// the answers of the command `vodoe run` calls can be collected into one file as they are) plus
// the flight it identifies ("c0-r3": campaign 0-based, run 1-based, the group attribute `flight` of
// the flight file), the method's name and the identification input ("vo_position" | "true_position":
// u = the VO position or the true position, y = the VO error). An entry with "error" is that
// flight's failed identification. Matrices as arrays of rows; "nan"/"inf" strings are read so that
// the checks name them.
//
//   std::vector<doe::OfflineModel> models = ReadModelsFile("models.json");
#pragma once

#include <string>
#include <vector>

#include "doe/offline_model_scoring.h"

namespace vodoe::results {

// Throws std::runtime_error with one sentence naming the file, the entry ("models[4]") and its
// flight when the file cannot be read, is not JSON, is not of the format above, or an entry lacks
// its flight, method or input or holds a malformed matrix. Sizes and values are checked when the
// models are scored (doe::ScoreFlightModels).
std::vector<doe::OfflineModel> ReadModelsFile(const std::string& path);

}  // namespace vodoe::results
