#include "adrcert/common/fields.h"

#include "common/check.h"

namespace adrcert {

std::string NumberRule::Expected() const {
  switch (kind) {
    case Kind::kFinite:
      return "a finite number";
    case Kind::kPositive:
      return "a positive number";
    case Kind::kNonNegative:
      return "a number >= 0";
    case Kind::kOpenClosed:
      return "a number in (" + internal::Num(lo) + ", " + internal::Num(hi) + "]";
    case Kind::kClosed:
    case Kind::kMagnitude:
      return "a number " + Range();
  }
  return "a number";
}

std::string NumberRule::Range() const {
  const std::string u = *unit ? std::string(" ") + unit : std::string();
  if (kind == Kind::kMagnitude) return "with |x| <= " + internal::Num(hi) + u;
  return "in [" + internal::Num(lo) + ", " + internal::Num(hi) + "]" + u;
}

}  // namespace adrcert
