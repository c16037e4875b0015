#pragma once
// The error of everything DDS: a participant, an endpoint or a security file that cannot be had.
#include <stdexcept>

namespace eco::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace eco::dds
