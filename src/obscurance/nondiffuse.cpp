#include "obscurance/nondiffuse.h"

#include "core/error.h"

namespace obscura {

namespace {
struct Entry {
  const char* name;
  NonDiffusePolicy policy;
};
constexpr Entry kPolicies[] = {{"reflect-distance", NonDiffusePolicy::kReflectDistance},
                               {"reflect-sum", NonDiffusePolicy::kReflectSum},
                               {"ambient", NonDiffusePolicy::kAmbient}};
}  // namespace

NonDiffusePolicy parse_nondiffuse_policy(const std::string& name) {
  for (const Entry& e : kPolicies)
    if (name == e.name) return e.policy;
  throw InputError("", "nondiffuse",
                   "unknown policy '" + name + "' (choose reflect-distance, reflect-sum, ambient)");
}

const char* nondiffuse_policy_name(NonDiffusePolicy policy) {
  for (const Entry& e : kPolicies)
    if (policy == e.policy) return e.name;
  return "?";
}

std::vector<std::string> nondiffuse_policy_names() {
  std::vector<std::string> names;
  for (const Entry& e : kPolicies) names.push_back(e.name);
  return names;
}

}  // namespace obscura
