#include "adrcert/model/fields.h"

#include "check.h"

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
  }
  return "a number";
}

}  // namespace adrcert
