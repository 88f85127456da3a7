#include "doe/identification_method_registry.h"

#include <cctype>
#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "doe/builtin_identification_methods.h"

namespace vodoe::doe {
namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, IdentificationMethodFactory> methods;
  IdentificationMethodFactory external;
};

Registry& TheRegistry() {
  static Registry registry;
  return registry;
}

}  // namespace

void RegisterIdentificationMethod(const std::string& name, IdentificationMethodFactory factory) {
  if (BuiltinSubspaceMethod(name)) {
    throw std::invalid_argument("The identification method '" + name + "' is built in; register yours under another name.");
  }
  if (name.empty()) throw std::invalid_argument("An identification method needs a name.");
  for (const char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) {
      throw std::invalid_argument("The identification method name '" + name +
                                  "' may hold only letters, digits, '-' and '_'.");
    }
  }
  if (!factory) throw std::invalid_argument("The identification method '" + name + "' was registered without a factory.");
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  if (!r.methods.emplace(name, std::move(factory)).second) {
    throw std::invalid_argument("The identification method '" + name + "' is registered already.");
  }
}

bool IsRegisteredIdentificationMethod(const std::string& name) {
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  return r.methods.count(name) != 0;
}

void SetExternalCommandMethodFactory(IdentificationMethodFactory factory) {
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  r.external = std::move(factory);
}

std::vector<std::unique_ptr<IdentificationMethod>> MakeIdentificationMethods(const AnalysisSpec& spec,
                                                                             const IdentificationContext& context) {
  std::vector<std::unique_ptr<IdentificationMethod>> methods;
  for (const IdentMethodSpec& m : spec.ident.methods) {
    if (const auto builtin = BuiltinSubspaceMethod(m.name); builtin && !m.external()) {
      methods.push_back(std::make_unique<SubspaceIdentificationMethod>(*builtin));
      continue;
    }
    IdentificationMethodFactory factory;
    {
      Registry& r = TheRegistry();
      const std::lock_guard<std::mutex> lock(r.mutex);
      if (m.external()) {
        factory = r.external;
      } else if (const auto it = r.methods.find(m.name); it != r.methods.end()) {
        factory = it->second;
      }
    }
    if (!factory) {
      throw std::invalid_argument(
          m.external() ? "The external identification method '" + m.name +
                             "' cannot be run by this program: external commands need the results library "
                             "(call vodoe::results::EnableExternalCommandMethods() first)."
                       : "The identification method '" + m.name + "' is neither built in nor registered.");
    }
    std::unique_ptr<IdentificationMethod> method = factory(m, context);
    if (!method) throw std::invalid_argument("The factory of the identification method '" + m.name + "' returned nothing.");
    methods.push_back(std::move(method));
  }
  return methods;
}

}  // namespace vodoe::doe
