#include "doe/study_spec.h"

#include <stdexcept>
#include <string>

#include "doe/yaml_reader.h"

namespace vodoe::doe {

void PowerStudyOptions::Validate() const {
  if (replicates.empty()) throw std::invalid_argument("The power study needs at least one replicate count; replicates is empty.");
  for (int r : replicates) {
    if (r < 1) {
      throw std::invalid_argument("Every replicate count of the power study must be at least 1, not " +
                                  std::to_string(r) + ".");
    }
  }
  if (campaigns < 1) {
    throw std::invalid_argument("The power study needs at least 1 campaign per replicate count, not " +
                                std::to_string(campaigns) + ".");
  }
  if (threads < 0) throw std::invalid_argument("threads must be 0 (the OpenMP default) or more, not " + std::to_string(threads) + ".");
  if (!(target > 0.0 && target < 1.0)) {
    throw std::invalid_argument("The target power must lie strictly between 0 and 1, not " + std::to_string(target) + ".");
  }
  if (analytic_max_replicates < 1) {
    throw std::invalid_argument("analytic_max_replicates must be at least 1, not " +
                                std::to_string(analytic_max_replicates) + ".");
  }
}

StudySpec ParseStudySpec(const YamlReader& r) {
  // plan: the planning study's candidates, read with their YAML by doe/plan.h (ParsePlan).
  r.AllowKeys({"power", "plan"});
  StudySpec spec;
  if (!r.Has("power")) return spec;
  const YamlReader p = r.Child("power");
  p.AllowKeys({"replicates", "campaigns", "target", "responses"});
  PowerStudyOptions o;
  if (p.Has("replicates")) {
    o.replicates = p.List<int>("replicates");
    if (o.replicates.empty()) p.Fail("replicates", "expected a non-empty list of replicate counts such as [1, 2, 3, 4]");
    for (int n : o.replicates) {
      if (n < 1) p.Fail("replicates", "every replicate count must be at least 1, found " + std::to_string(n));
    }
  }
  o.campaigns = p.Get<int>("campaigns", o.campaigns);
  if (o.campaigns < 1) p.Fail("campaigns", "expected at least 1 campaign, found " + std::to_string(o.campaigns));
  o.target = p.Get<double>("target", o.target);
  if (!(o.target > 0.0 && o.target < 1.0)) {
    p.Fail("target", "expected a power strictly between 0 and 1, found " + p.Node()["target"].as<std::string>());
  }
  o.responses = p.List<std::string>("responses");
  o.Validate();  // the rules above are all of its rules; kept as the one authority
  spec.power = o;
  return spec;
}

}  // namespace vodoe::doe
