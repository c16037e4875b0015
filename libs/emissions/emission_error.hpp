#pragma once
// The one exception type of the emission model, so callers can tell a broken model file from
// other failures and report it as bad input.
#include <stdexcept>

namespace eco::emissions {

// A model file that cannot be used: missing, not JSON, wrong structure or a bad number. The
// message names the file, the submodel (model year, source type, fuel) where known, and the fault.
class EmissionModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace eco::emissions
