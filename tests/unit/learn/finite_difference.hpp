#pragma once
// Central finite differences for checking analytic gradients of float networks. The loss is
// evaluated in float, so the step must be large enough that rounding (~1e-7 relative) stays
// small against the difference, yet small enough that curvature does not matter: 1e-3 on
// parameters of order 0.1..1. Gradients are compared as whole vectors by relative error, which
// is robust to the few components that are tiny.
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <functional>

#include "learn/normal.hpp"

namespace eco::learn::testing {

inline Eigen::VectorXd numeric_gradient(const std::function<double(const Eigen::VectorXf&)>& loss,
                                        const Eigen::VectorXf& at, float step = 1e-3f) {
  Eigen::VectorXd g(at.size());
  Eigen::VectorXf x = at;
  for (Eigen::Index i = 0; i < at.size(); ++i) {
    x(i) = at(i) + step;
    const double up = loss(x);
    x(i) = at(i) - step;
    const double down = loss(x);
    x(i) = at(i);
    // The actual step in float, not the nominal one.
    const double h = static_cast<double>(at(i) + step) - static_cast<double>(at(i) - step);
    g(i) = (up - down) / h;
  }
  return g;
}

inline double relative_error(const Eigen::VectorXf& analytic, const Eigen::VectorXd& numeric) {
  const Eigen::VectorXd a = analytic.cast<double>();
  return (a - numeric).norm() / std::max(1e-12, std::max(a.norm(), numeric.norm()));
}

// A rows x cols matrix of seeded standard normal draws times `scale`: test inputs.
inline Eigen::MatrixXf normal_matrix(int rows, int cols, std::uint64_t seed, float scale = 1.0f) {
  NormalSampler normal(seed);
  Eigen::MatrixXf x(rows, cols);
  for (float& v : x.reshaped()) v = scale * static_cast<float>(normal.next());
  return x;
}

}  // namespace eco::learn::testing
