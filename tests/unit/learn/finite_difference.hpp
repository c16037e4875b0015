#pragma once
// Central finite differences for checking analytic gradients of float networks. The loss is
// evaluated in float, so the step must be large enough that rounding (~1e-7 relative) stays
// small against the difference, yet small enough that curvature does not matter: 1e-3 on
// parameters of order 0.1..1. Gradients are compared as whole vectors by relative error, which
// is robust to the few components that are tiny.
#include <Eigen/Core>
#include <algorithm>
#include <functional>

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

}  // namespace eco::learn::testing
