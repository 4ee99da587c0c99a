#include "adrcert/model/compensation.h"

#include "adrcert/common/fields.h"

namespace adrcert {

std::string_view ToString(DisturbanceCompensation wc) {
  return wc == DisturbanceCompensation::kObserver ? "observer" : "off";
}

std::string_view ToString(HuDesign h) {
  // In declaration order: kNone, kReference, kEstimate.
  return NameByIndex(h, {"none", "reference", "estimate"});
}

}  // namespace adrcert
