#include "doe/analysis_spec.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "doe/identification_method_registry.h"
#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

// The first rule `spec` breaks, as (dotted key, message), or nothing. One list of rules serves
// Validate() and the parser (which reports it at the key's file position).
std::optional<std::pair<std::string, std::string>> FirstViolation(const AnalysisSpec& s) {
  if (s.estimator == estimation::AllanEstimator::kModified) {
    return std::pair<std::string, std::string>(
        "estimator", "the modified Allan variance cannot be fitted with the noise terms' closed forms of the plain "
                     "Allan variance; use overlapping or non_overlapping");
  }
  if (s.taus == estimation::TauGrid::kExplicit) {
    return std::pair<std::string, std::string>("taus", "expected octave, decade or all");
  }
  if (s.ident.methods.empty()) {
    return std::pair<std::string, std::string>("ident.methods", "must list at least one method, the primary method first");
  }
  if (const auto primary = BuiltinSubspaceMethod(s.ident.methods.front().name); primary && *primary != s.ident.method) {
    return std::pair<std::string, std::string>("ident.methods",
                                               "must list at least one method, the primary method first");
  }
  for (std::size_t i = 0; i < s.ident.methods.size(); ++i) {
    const IdentMethodSpec& m = s.ident.methods[i];
    const std::string key = "ident.methods";
    if (m.name.empty()) return std::pair<std::string, std::string>(key, "an entry has no name; give each method a name");
    for (const char c : m.name) {
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) {
        return std::pair<std::string, std::string>(
            key, "the method name '" + m.name + "' may hold only letters, digits, '-' and '_' (it names the group "
                 "/flights/ident_variants/NAME.INPUT)");
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (m.name == s.ident.methods[j].name) {
        return std::pair<std::string, std::string>(key, "lists " + m.name + " twice; give each method once");
      }
    }
    const bool builtin = BuiltinSubspaceMethod(m.name).has_value();
    if (m.external() && builtin) {
      return std::pair<std::string, std::string>(
          key, "'" + m.name + "' is a built-in method and cannot name a command; call the external method otherwise");
    }
    if (m.external() && m.command.front().empty()) {
      return std::pair<std::string, std::string>(key, "the command of " + m.name + " has an empty program name");
    }
    if (!m.external() && !builtin && !IsRegisteredIdentificationMethod(m.name)) {
      return std::pair<std::string, std::string>(
          key, "'" + m.name + "' is neither built in (moesp, po-moesp, indirect-po-moesp) nor a registered C++ method "
               "(doe::RegisterIdentificationMethod); an external method needs a command");
    }
    if (!(m.timeout > 0.0) || !std::isfinite(m.timeout)) {
      return std::pair<std::string, std::string>(
          key, "the timeout of " + m.name + " must be a positive number of seconds, found " + std::to_string(m.timeout));
    }
    if (m.order < -1 || (m.order >= 0 && m.order >= s.ident.block_rows && !m.external())) {
      return std::pair<std::string, std::string>(
          key, "the order " + std::to_string(m.order) + " of " + m.name + " must be 1 or more, or auto (0), and below "
               "the block rows (" + std::to_string(s.ident.block_rows) + ")");
    }
  }
  if (s.ident.inputs.empty()) {
    return std::pair<std::string, std::string>("ident.inputs", "must list at least one of vo_position, true_position");
  }
  if (s.ident.inputs.size() == 2 && s.ident.inputs[0] == s.ident.inputs[1]) {
    return std::pair<std::string, std::string>(
        "ident.inputs", "lists " + IdentInputName(s.ident.inputs[0]) + " twice; give each input once");
  }
  if (s.ident.inputs.size() > 2) {
    return std::pair<std::string, std::string>("ident.inputs", "has " + std::to_string(s.ident.inputs.size()) +
                                                                   " entries; there are only vo_position and true_position");
  }
  if (s.ident.block_rows < 2) {
    return std::pair<std::string, std::string>(
        "ident.block_rows", "must be 2 or more, found " + std::to_string(s.ident.block_rows));
  }
  if (s.ident.order < 0) {
    return std::pair<std::string, std::string>(
        "ident.order", "must be 1 or more, or auto (0), found " + std::to_string(s.ident.order));
  }
  if (s.ident.order >= s.ident.block_rows) {
    return std::pair<std::string, std::string>(
        "ident.order", "the order " + std::to_string(s.ident.order) + " must be smaller than the block rows (" +
                           std::to_string(s.ident.block_rows) + "); raise ident.block_rows or lower the order");
  }
  if (s.anova.sstype < 1 || s.anova.sstype > 3) {
    return std::pair<std::string, std::string>(
        "anova.sstype", "expected 1, 2 or 3 (sequential, hierarchical or marginal sums of squares), found " +
                            std::to_string(s.anova.sstype));
  }
  if (!(s.anova.alpha > 0.0 && s.anova.alpha < 1.0)) {
    return std::pair<std::string, std::string>(
        "anova.alpha", "the significance level must lie strictly between 0 and 1, found " + std::to_string(s.anova.alpha));
  }
  if (s.anova.permutations < 19 || s.anova.permutations > 1000000) {
    return std::pair<std::string, std::string>(
        "anova.permutations", "expected 19 to 1000000 permutations (fewer cannot give p < 0.05), found " +
                                  std::to_string(s.anova.permutations));
  }
  if (s.anova.test != AnovaTest::kF && s.anova.sstype != 3) {
    return std::pair<std::string, std::string>(
        "anova.test", AnovaTestName(s.anova.test) + " tests the Type III sources (each against every other term); "
                      "set sstype: 3, found sstype " + std::to_string(s.anova.sstype));
  }
  if (s.anova.test == AnovaTest::kTobit && s.anova.transform != estimation::ResponseTransform::kNone) {
    return std::pair<std::string, std::string>(
        "anova.test", "tobit models the responses censored at 0 on their own scale; set transform: none, found transform " +
                          estimation::ResponseTransformName(s.anova.transform));
  }
  if (s.anova.test == AnovaTest::kWild && (s.anova.bootstrap < 19 || s.anova.bootstrap > 100000)) {
    return std::pair<std::string, std::string>(
        "anova.bootstrap", "the wild bootstrap needs 19 to 100000 draws (fewer cannot give p < 0.05; it has no "
                           "draw-free reference), found " + std::to_string(s.anova.bootstrap));
  }
  if (s.anova.bootstrap != 0 && (s.anova.bootstrap < 19 || s.anova.bootstrap > 100000)) {
    return std::pair<std::string, std::string>(
        "anova.bootstrap", "expected 0 (the F-scale reference) or 19 to 100000 bootstrap draws (fewer cannot give "
                           "p < 0.05), found " + std::to_string(s.anova.bootstrap));
  }
  if (s.anova.weights == AnovaWeights::kFitSe && s.anova.test != AnovaTest::kF) {
    return std::pair<std::string, std::string>(
        "anova.weights", "fit_se weights the least-squares F test; use test: f with it, found test " +
                             AnovaTestName(s.anova.test));
  }
  if (s.anova.weights == AnovaWeights::kFitSe && s.anova.transform != estimation::ResponseTransform::kNone) {
    return std::pair<std::string, std::string>(
        "anova.weights", "the fits' standard errors are on the untransformed scale; set transform: none, found transform " +
                             estimation::ResponseTransformName(s.anova.transform));
  }
  return std::nullopt;
}

std::string EstimatorName(estimation::AllanEstimator e) {
  switch (e) {
    case estimation::AllanEstimator::kOverlapping: return "overlapping";
    case estimation::AllanEstimator::kNonOverlapping: return "non_overlapping";
    case estimation::AllanEstimator::kModified: break;
  }
  return "modified";
}

// The shortest text that reads back as the same double.
std::string ShortestNumber(double v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

// One entry of ident.methods: a name ("po-moesp", a registered method) or a mapping
// {name, command, order, timeout}.
IdentMethodSpec ParseMethodEntry(const YamlReader& ident, const YAML::Node& entry, std::size_t index) {
  const std::string key = "methods[" + std::to_string(index) + "]";
  IdentMethodSpec m;
  if (entry.IsScalar()) {
    m.name = entry.Scalar();
    if (!BuiltinSubspaceMethod(m.name) && !IsRegisteredIdentificationMethod(m.name)) {
      ident.Fail(key, "expected moesp, po-moesp, indirect-po-moesp, a registered C++ method or a mapping "
                      "{name, command, order, timeout} of an external method, found '" + m.name + "'");
    }
    return m;
  }
  if (!entry.IsMap()) ident.Fail(key, "expected a method name or a mapping {name, command, order, timeout}");
  const YamlReader r(entry, ident.Path() + "." + key, ident.Source());
  r.AllowKeys({"name", "command", "order", "timeout"});
  m.name = r.Require<std::string>("name");
  if (r.Has("command")) {
    const YAML::Node command = entry["command"];
    if (command.IsScalar()) {
      r.Fail("command", "expected a list [program, argument, …] (it is run without a shell), found the text '" +
                            command.Scalar() + "'");
    }
    m.command = r.List<std::string>("command");
    if (m.command.empty()) r.Fail("command", "expected at least the program to run");
  }
  if (r.Has("order")) {
    const YAML::Node order = entry["order"];
    if (order.IsScalar() && order.Scalar() == "auto") {
      m.order = 0;
    } else {
      m.order = r.As<int>(order, "order");
      if (m.order < 0) r.Fail("order", "must be 1 or more, or auto (0), found " + std::to_string(m.order));
    }
  }
  m.timeout = r.Get<double>("timeout", m.timeout);
  if (!(m.timeout > 0.0) || !std::isfinite(m.timeout)) {
    r.Fail("timeout", "must be a positive number of seconds, found " + std::to_string(m.timeout));
  }
  return m;
}

// A method as DescribeAnalysis names it: the bare name for a built-in or registered method with
// the analysis' order (as before external methods existed), else name{order=…;command=[…];timeout=…}.
std::string DescribeMethod(const IdentMethodSpec& m) {
  if (!m.external() && m.order == -1) return m.name;
  std::string text = m.name + "{order=" + std::to_string(m.order);
  if (m.external()) {
    text += ";command=[";
    for (std::size_t i = 0; i < m.command.size(); ++i) {
      text += i ? ",\"" : "\"";
      for (const char c : m.command[i]) text += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
      text += '"';
    }
    text += "];timeout=" + ShortestNumber(m.timeout);
  }
  return text + "}";
}

}  // namespace

std::string TauGridName(estimation::TauGrid grid) {
  switch (grid) {
    case estimation::TauGrid::kOctave: return "octave";
    case estimation::TauGrid::kDecade: return "decade";
    case estimation::TauGrid::kAll: return "all";
    case estimation::TauGrid::kExplicit: break;
  }
  return "explicit";
}

std::optional<estimation::SubspaceMethod> BuiltinSubspaceMethod(const std::string& name) {
  try {
    return estimation::ParseSubspaceMethod(name);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

std::string IdentInputName(IdentInput input) {
  return input == IdentInput::kTruePosition ? "true_position" : "vo_position";
}

IdentInput ParseIdentInput(const std::string& name) {
  if (name == "vo_position") return IdentInput::kVoPosition;
  if (name == "true_position") return IdentInput::kTruePosition;
  throw std::invalid_argument("The identification input '" + name + "' is not one of vo_position, true_position.");
}

void AnalysisSpec::Validate() const {
  if (const auto v = FirstViolation(*this)) throw std::invalid_argument("analysis." + v->first + ": " + v->second + ".");
}

std::string AnovaModelChoiceName(AnovaModelChoice model) {
  switch (model) {
    case AnovaModelChoice::kAuto: return "auto";
    case AnovaModelChoice::kMain: return "main";
    case AnovaModelChoice::kTwoWay: return "2way";
    case AnovaModelChoice::kFull: return "full";
  }
  return "auto";
}

std::string AnovaTestName(AnovaTest test) {
  switch (test) {
    case AnovaTest::kF: return "f";
    case AnovaTest::kPermutation: return "permutation";
    case AnovaTest::kTobit: return "tobit";
    case AnovaTest::kWild: break;
  }
  return "wild";
}

std::string WildAuxiliaryName(WildAuxiliary auxiliary) {
  return auxiliary == WildAuxiliary::kRademacher ? "rademacher" : "webb";
}

AnovaTest ParseAnovaTest(const std::string& name) {
  if (name == "f") return AnovaTest::kF;
  if (name == "permutation") return AnovaTest::kPermutation;
  if (name == "tobit") return AnovaTest::kTobit;
  if (name == "wild") return AnovaTest::kWild;
  throw std::invalid_argument("Unknown ANOVA test '" + name + "'; expected f, permutation, tobit or wild.");
}

std::string AnovaWeightsName(AnovaWeights weights) { return weights == AnovaWeights::kNone ? "none" : "fit_se"; }

AnovaWeights ParseAnovaWeights(const std::string& name) {
  if (name == "none") return AnovaWeights::kNone;
  if (name == "fit_se") return AnovaWeights::kFitSe;
  throw std::invalid_argument("Unknown ANOVA weights '" + name + "'; expected none or fit_se.");
}

AnovaModelChoice ParseAnovaModelChoice(const std::string& name) {
  if (name == "auto") return AnovaModelChoice::kAuto;
  if (name == "main") return AnovaModelChoice::kMain;
  if (name == "2way") return AnovaModelChoice::kTwoWay;
  if (name == "full") return AnovaModelChoice::kFull;
  throw std::invalid_argument("The ANOVA model '" + name + "' is not one of auto, main, 2way, full.");
}

AnalysisSpec ParseAnalysisSpec(const YamlReader& r) {
  r.AllowKeys({"noise_model", "taus", "estimator", "ident", "anova"});
  AnalysisSpec s;
  if (r.Has("noise_model")) {
    const std::string name = r.Require<std::string>("noise_model");
    try {
      s.noise_model = estimation::ParseNoiseModel(name);
    } catch (const std::invalid_argument&) {
      r.Fail("noise_model", "expected nk, nkgm, nkgmr or auto, found '" + name + "'");
    }
  }
  const std::string taus = r.Get<std::string>("taus", "octave");
  if (taus == "octave") {
    s.taus = estimation::TauGrid::kOctave;
  } else if (taus == "decade") {
    s.taus = estimation::TauGrid::kDecade;
  } else if (taus == "all") {
    s.taus = estimation::TauGrid::kAll;
  } else {
    r.Fail("taus", "expected octave, decade or all, found '" + taus + "'");
  }
  const std::string estimator = r.Get<std::string>("estimator", "overlapping");
  if (estimator == "overlapping") {
    s.estimator = estimation::AllanEstimator::kOverlapping;
  } else if (estimator == "non_overlapping") {
    s.estimator = estimation::AllanEstimator::kNonOverlapping;
  } else if (estimator == "modified") {
    s.estimator = estimation::AllanEstimator::kModified;  // refused below, with the reason
  } else {
    r.Fail("estimator", "expected overlapping or non_overlapping, found '" + estimator + "'");
  }
  std::optional<YamlReader> ident, anova;
  if (r.Has("ident")) {
    ident = r.Child("ident");
    ident->AllowKeys({"method", "methods", "inputs", "order", "block_rows", "feedthrough"});
    if (ident->Has("method") && ident->Has("methods")) {
      ident->Fail("methods", "give method (one) or methods (a list), not both");
    }
    if (ident->Has("methods")) {
      s.ident.methods.clear();
      const YAML::Node list = ident->Node()["methods"];
      if (!list.IsSequence()) ident->Fail("methods", "expected a list of methods");
      for (std::size_t i = 0; i < list.size(); ++i) s.ident.methods.push_back(ParseMethodEntry(*ident, list[i], i));
      if (s.ident.methods.empty()) ident->Fail("methods", "must list at least one of po-moesp, moesp, indirect-po-moesp");
      if (const auto primary = BuiltinSubspaceMethod(s.ident.methods.front().name)) s.ident.method = *primary;
    }
    if (ident->Has("inputs")) {
      s.ident.inputs.clear();
      for (const std::string& input : ident->List<std::string>("inputs")) {
        try {
          s.ident.inputs.push_back(ParseIdentInput(input));
        } catch (const std::invalid_argument&) {
          ident->Fail("inputs", "expected vo_position or true_position, found '" + input + "'");
        }
      }
    }
    if (ident->Has("method")) {
      const std::string method = ident->Require<std::string>("method");
      try {
        s.ident.method = estimation::ParseSubspaceMethod(method);
        s.ident.methods = {IdentMethodSpec{.name = method}};
      } catch (const std::invalid_argument&) {
        ident->Fail("method", "expected moesp, po-moesp or indirect-po-moesp, found '" + method + "'");
      }
    }
    if (ident->Has("order")) {
      const YAML::Node order = ident->Node()["order"];
      if (order.IsScalar() && order.Scalar() == "auto") {
        s.ident.order = 0;
      } else {
        try {
          s.ident.order = ident->As<int>(order, "order");
        } catch (const ScenarioError&) {
          ident->Fail("order", "expected a whole number (1 or more, or 0 for automatic) or auto, found '" +
                                   (order.IsScalar() ? order.Scalar() : std::string("a list or mapping")) + "'");
        }
      }
    }
    s.ident.block_rows = ident->Get<int>("block_rows", s.ident.block_rows);
    s.ident.feedthrough = ident->Get<bool>("feedthrough", s.ident.feedthrough);
  }
  if (r.Has("anova")) {
    anova = r.Child("anova");
    anova->AllowKeys({"model", "sstype", "alpha", "transform", "test", "permutations", "weights", "scale", "bootstrap",
                      "hc", "auxiliary"});
    if (anova->Has("test")) {
      const std::string test = anova->Require<std::string>("test");
      try {
        s.anova.test = ParseAnovaTest(test);
      } catch (const std::invalid_argument&) {
        anova->Fail("test", "expected f, permutation, tobit or wild, found '" + test + "'");
      }
    }
    if (anova->Has("weights")) {
      const std::string weights = anova->Require<std::string>("weights");
      try {
        s.anova.weights = ParseAnovaWeights(weights);
      } catch (const std::invalid_argument&) {
        anova->Fail("weights", "expected none or fit_se, found '" + weights + "'");
      }
    }
    s.anova.permutations = anova->Get<int>("permutations", s.anova.permutations);
    if (anova->Has("scale")) {
      if (anova->Node()["scale"].IsSequence()) {
        s.anova.scale = TobitScale::kFactors;
        s.anova.scale_factors = anova->List<std::string>("scale");
        if (s.anova.scale_factors.empty()) {
          anova->Fail("scale", "expected common, main or a list of one or more factors, found an empty list");
        }
      } else {
        const std::string scale = anova->Require<std::string>("scale");
        if (scale == "common") {
          s.anova.scale = TobitScale::kCommon;
        } else if (scale == "main") {
          s.anova.scale = TobitScale::kMain;
        } else {
          anova->Fail("scale", "expected common, main or a list of factors such as [tav], found '" + scale + "'");
        }
      }
      if (s.anova.test != AnovaTest::kTobit) {
        anova->Fail("scale", "the scale model is that of test tobit; found test " + AnovaTestName(s.anova.test));
      }
    }
    if (s.anova.test == AnovaTest::kWild) s.anova.bootstrap = 999;  // the wild draws are cheap (no refit)
    s.anova.bootstrap = anova->Get<int>("bootstrap", s.anova.bootstrap);
    if (anova->Has("bootstrap") && s.anova.test != AnovaTest::kTobit && s.anova.test != AnovaTest::kWild) {
      anova->Fail("bootstrap", "the bootstrap is the reference distribution of test tobit or wild; found test " +
                                   AnovaTestName(s.anova.test));
    }
    if (anova->Has("hc")) {
      const std::string hc = anova->Require<std::string>("hc");
      if (hc == "hc2") {
        s.anova.hc = estimation::HcType::kHC2;
      } else if (hc == "hc3") {
        s.anova.hc = estimation::HcType::kHC3;
      } else {
        anova->Fail("hc", "expected hc2 or hc3, found '" + hc + "'");
      }
      if (s.anova.test != AnovaTest::kWild) {
        anova->Fail("hc", "the sandwich covariance is that of test wild; found test " + AnovaTestName(s.anova.test));
      }
    }
    if (anova->Has("auxiliary")) {
      const std::string auxiliary = anova->Require<std::string>("auxiliary");
      if (auxiliary == "rademacher") {
        s.anova.auxiliary = WildAuxiliary::kRademacher;
      } else if (auxiliary == "webb") {
        s.anova.auxiliary = WildAuxiliary::kWebb;
      } else {
        anova->Fail("auxiliary", "expected rademacher or webb, found '" + auxiliary + "'");
      }
      if (s.anova.test != AnovaTest::kWild) {
        anova->Fail("auxiliary", "the multipliers' distribution is that of test wild; found test " +
                                     AnovaTestName(s.anova.test));
      }
    }
    if (anova->Has("transform")) {
      const std::string transform = anova->Require<std::string>("transform");
      try {
        s.anova.transform = estimation::ParseResponseTransform(transform);
      } catch (const std::invalid_argument&) {
        anova->Fail("transform", "expected none, log or boxcox, found '" + transform + "'");
      }
    }
    if (anova->Has("model")) {
      const std::string model = anova->Require<std::string>("model");
      try {
        s.anova.model = ParseAnovaModelChoice(model);
      } catch (const std::invalid_argument&) {
        anova->Fail("model", "expected auto, main, 2way or full, found '" + model + "'");
      }
    }
    s.anova.sstype = anova->Get<int>("sstype", s.anova.sstype);
    s.anova.alpha = anova->Get<double>("alpha", s.anova.alpha);
  }
  if (const auto v = FirstViolation(s)) {
    const std::string& key = v->first;
    const auto dot = key.find('.');
    if (dot == std::string::npos) r.Fail(key, v->second);
    const std::optional<YamlReader>& section = key.compare(0, dot, "ident") == 0 ? ident : anova;
    // A rule on a sub-key the file did not give (a default broke it together with another key)
    // is reported at the section, or at `analysis` itself.
    if (!section) r.Fail(key, v->second);
    section->Fail(key.substr(dot + 1), v->second);
  }
  return s;
}

std::string TobitScaleName(const AnalysisSpec::Anova& anova) {
  switch (anova.scale) {
    case TobitScale::kCommon: return "common";
    case TobitScale::kMain: return "main";
    case TobitScale::kFactors: break;
  }
  std::string names;
  for (std::size_t i = 0; i < anova.scale_factors.size(); ++i) names += (i ? "," : "") + anova.scale_factors[i];
  return names;
}

std::string DescribeAnalysis(const AnalysisSpec& s) {
  // The lists are named only when they go beyond the one-method, VO-input default, so that the
  // description (and the journals that store it) of every earlier analysis stays the same.
  std::string variants;
  const bool plain = s.ident.methods.size() == 1 && DescribeMethod(s.ident.methods.front()) ==
                                                        estimation::ToString(s.ident.method);
  if (!plain || s.ident.inputs != std::vector<IdentInput>{IdentInput::kVoPosition}) {
    variants = " ident.methods=";
    for (std::size_t i = 0; i < s.ident.methods.size(); ++i) variants += (i ? "," : "") + DescribeMethod(s.ident.methods[i]);
    variants += " ident.inputs=";
    for (std::size_t i = 0; i < s.ident.inputs.size(); ++i) variants += (i ? "," : "") + IdentInputName(s.ident.inputs[i]);
  }
  return "noise_model=" + estimation::NoiseModelName(s.noise_model) + " taus=" + TauGridName(s.taus) +
         " estimator=" + EstimatorName(s.estimator) + " ident.method=" + estimation::ToString(s.ident.method) +
         " ident.order=" + std::to_string(s.ident.order) + " ident.block_rows=" + std::to_string(s.ident.block_rows) +
         " ident.feedthrough=" + (s.ident.feedthrough ? "true" : "false") + variants +
         " anova.model=" + AnovaModelChoiceName(s.anova.model) + " anova.sstype=" + std::to_string(s.anova.sstype) +
         " anova.alpha=" + ShortestNumber(s.anova.alpha) +
         (s.anova.transform == estimation::ResponseTransform::kNone
              ? std::string()
              : " anova.transform=" + estimation::ResponseTransformName(s.anova.transform)) +
         (s.anova.test == AnovaTest::kF ? std::string() : " anova.test=" + AnovaTestName(s.anova.test)) +
         (s.anova.test == AnovaTest::kPermutation ? " anova.permutations=" + std::to_string(s.anova.permutations)
                                                   : std::string()) +
         (s.anova.test == AnovaTest::kTobit
              ? " anova.scale=" + TobitScaleName(s.anova) + " anova.bootstrap=" + std::to_string(s.anova.bootstrap)
              : std::string()) +
         (s.anova.test == AnovaTest::kWild
              ? " anova.hc=" + estimation::HcTypeName(s.anova.hc) + " anova.auxiliary=" +
                    WildAuxiliaryName(s.anova.auxiliary) + " anova.bootstrap=" + std::to_string(s.anova.bootstrap)
              : std::string()) +
         (s.anova.weights == AnovaWeights::kNone ? std::string() : " anova.weights=" + AnovaWeightsName(s.anova.weights));
}

}  // namespace vodoe::doe
