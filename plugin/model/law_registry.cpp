#include "model/law_registry.h"

#include <deque>

#include "model/laws/consensus_law.h"
#include "model/laws/expression_law.h"
#include "model/laws/flatbed_law.h"
#include "model/laws/idm_law.h"
#include "model/laws/linear_law.h"
#include "model/laws/path_law.h"
#include "model/laws/ovrv_law.h"
#include "model/laws/plexe_acc_law.h"
#include "model/laws/ploeg_law.h"
#include "model/laws/sumo_acc_law.h"
#include "model/laws/sumo_cacc_law.h"
#include "util/error.h"

namespace accattack {

bool LawAttributes::Bool(const char* name, bool fallback) const {
  const std::optional<std::string> v = OptionalString(name);
  if (!v) return fallback;
  if (*v != "true" && *v != "false") {
    Fail(std::string(name) + "=\"" + *v + "\", expected true or false");
  }
  return *v == "true";
}

namespace {
// The project's laws, in the order messages list them. A new law adds its line here.
std::deque<LawEntry>& Entries() {  // a deque: FindLaw's pointers survive RegisterLaw
  static std::deque<LawEntry> entries = {
      OvrvLawEntry(), IdmLawEntry(), SumoAccLawEntry(), SumoCaccLawEntry(), LinearLawEntry(),
      ExpressionLawEntry(), PlexeAccLawEntry(), PloegLawEntry(), PathLawEntry(),
      FlatbedLawEntry(), ConsensusLawEntry(),
  };
  return entries;
}
}  // namespace

void RegisterLaw(LawEntry entry) {
  if (entry.name.empty()) throw InvalidInput("RegisterLaw: a law needs a name");
  if (!entry.read) throw InvalidInput("RegisterLaw: law '" + entry.name + "' has no reader");
  if (FindLaw(entry.name) != nullptr) {
    throw InvalidInput("RegisterLaw: a law named '" + entry.name + "' is registered already");
  }
  Entries().push_back(std::move(entry));
}

const LawEntry* FindLaw(const std::string& name) {
  for (const LawEntry& e : Entries()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

std::vector<std::string> LawNames() {
  std::vector<std::string> names;
  for (const LawEntry& e : Entries()) names.push_back(e.name);
  return names;
}

std::string LawNamesText() {
  const std::vector<std::string> names = LawNames();
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += names[i];
  }
  return out;
}

}  // namespace accattack
