#include "adrcert/analysis/edge.h"

#include "adrcert/common/fields.h"

namespace adrcert {

std::string_view ToString(EdgeStatus s) {
  // In declaration order: kFound, kEmpty, kUndecided, kNotApplicable.
  return NameByIndex(s, {"found", "empty", "undecided", "not_applicable"});
}

}  // namespace adrcert
