#include "results/models_file.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "results/external_ident_method.h"

namespace vodoe::results {
namespace {

using json = nlohmann::json;

// The string `key` of the entry, else the file's default; "" when neither has it.
std::string Label(const json& entry, const json& file, const char* key, const std::string& where) {
  for (const json* j : {&entry, &file}) {
    if (!j->contains(key)) continue;
    const json& v = j->at(key);
    if (!v.is_string() || v.get<std::string>().empty()) {
      throw std::runtime_error(where + ": \"" + key + "\" is " + v.dump() + "; expected a non-empty string.");
    }
    return v.get<std::string>();
  }
  return "";
}

}  // namespace

std::vector<doe::OfflineModel> ReadModelsFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("The models file '" + path + "' cannot be opened.");
  std::stringstream text;
  text << in.rdbuf();
  const json file = ParseAnswerJson(text.str(), "The models file '" + path + "'");
  const std::string where = "The models file '" + path + "'";
  if (!file.is_object() || file.value("format", json()) != "vodoe-models") {
    throw std::runtime_error(where + " is not an object with \"format\": \"vodoe-models\" (README, \"Score models "
                             "identified by any tool\").");
  }
  if (file.value("version", json()) != 1) {
    throw std::runtime_error(where + " has \"version\" " + file.value("version", json()).dump() +
                             "; this vodoe reads version 1.");
  }
  if (!file.contains("models") || !file.at("models").is_array()) {
    throw std::runtime_error(where + " has no array \"models\".");
  }
  std::vector<doe::OfflineModel> models;
  const json& entries = file.at("models");
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const json& e = entries[i];
    doe::OfflineModel m;
    m.where = "'" + path + "', models[" + std::to_string(i) + "]";
    if (!e.is_object()) throw std::runtime_error("The models file " + m.where + " is not a JSON object.");
    m.flight = Label(e, json::object(), "flight", "The models file " + m.where);
    if (m.flight.empty()) throw std::runtime_error("The models file " + m.where + " has no \"flight\" (e.g. \"c0-r3\").");
    const std::string at = "The models file " + m.where + " (flight " + m.flight + ")";
    m.method = Label(e, file, "method", at);
    m.input = Label(e, file, "input", at);
    if (m.method.empty()) throw std::runtime_error(at + " has no \"method\", and the file gives none for every entry.");
    if (m.input.empty()) throw std::runtime_error(at + " has no \"input\" (vo_position or true_position), and the file gives none for every entry.");
    if (e.contains("error")) {
      m.error = AnswerError(e);
    } else {
      try {
        m.model = AnswerModel(e);
      } catch (const std::exception& ex) {
        throw std::runtime_error(at + ": " + ex.what() + ".");
      }
    }
    models.push_back(std::move(m));
  }
  return models;
}

}  // namespace vodoe::results
