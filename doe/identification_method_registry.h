// The identification methods by name: the built-in subspace methods, C++ methods registered by
// a user's program, and the factory of external command methods (`command:` entries of
// analysis.ident.methods, installed by the results layer: results::EnableExternalCommandMethods).
//
//   doe::RegisterIdentificationMethod("mine", [](const doe::IdentMethodSpec&, const doe::IdentificationContext&) {
//     return std::make_unique<Mine>();                 // Mine : doe::IdentificationMethod
//   });
//   // then `analysis: {ident: {methods: [po-moesp, mine]}}` in a scenario, and doe::RunFlights…
//
// Register before parsing the scenario that names the method. The registry is process-wide and
// safe to use from several threads; the runner builds one method object per run
// (MakeIdentificationMethods) and calls it from every worker thread.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "doe/analysis_spec.h"
#include "doe/identification_method.h"

namespace vodoe::doe {

// What a run gives the methods it builds.
struct IdentificationContext {
  // A folder for the files of external methods (one sub-folder per flight, method and input;
  // those of failed flights are kept); empty: a fresh folder under the system's temporary folder.
  std::string work_dir{};
};

using IdentificationMethodFactory =
    std::function<std::unique_ptr<IdentificationMethod>(const IdentMethodSpec& spec, const IdentificationContext& context)>;

// Registers a C++ method under `name` (letters, digits, '-', '_'). Throws std::invalid_argument
// for a name that is built in, taken, or malformed, or an empty factory.
void RegisterIdentificationMethod(const std::string& name, IdentificationMethodFactory factory);
bool IsRegisteredIdentificationMethod(const std::string& name);

// The factory of methods whose spec has a command (replaces any earlier one).
void SetExternalCommandMethodFactory(IdentificationMethodFactory factory);

// One method object per entry of analysis.ident.methods, in order. Throws std::invalid_argument for
// a name neither built in nor registered, or an external method when no command factory is set.
std::vector<std::unique_ptr<IdentificationMethod>> MakeIdentificationMethods(const AnalysisSpec& spec,
                                                                             const IdentificationContext& context);

}  // namespace vodoe::doe
