#pragma once
// The NeuralMOVES network, 5 -> 64 -> 64 -> 1 with tanh after the two hidden layers, written once
// for any scalar type: the exact path instantiates it in double for one sample, the simulator's
// batch path in float for many vehicles at once, so both evaluate the same maths.
#include <Eigen/Core>

namespace eco::emissions {

// Network inputs in the order NeuralMOVES was trained with.
enum NetworkInput : int {
  kTemperatureInput = 0,  // degrees Celsius
  kHumidityInput = 1,     // relative humidity, percent
  kSpeedInput = 2,        // m/s
  kAccelInput = 3,        // m/s^2
  kGradeInput = 4,        // percent
};

template <typename Scalar>
struct Network {
  static constexpr int kInputs = 5;
  static constexpr int kHidden = 64;

  // One sample per column, so a batch of vehicles is a single matrix product per layer.
  using Inputs = Eigen::Matrix<Scalar, kInputs, Eigen::Dynamic>;
  using Hidden = Eigen::Matrix<Scalar, kHidden, Eigen::Dynamic>;
  using Outputs = Eigen::Matrix<Scalar, 1, Eigen::Dynamic>;

  // Weights are stored as in the file, weight[out][in], so each layer is y = W x + b.
  Eigen::Matrix<Scalar, kHidden, kInputs> w1 = decltype(w1)::Zero();
  Eigen::Matrix<Scalar, kHidden, 1> b1 = decltype(b1)::Zero();
  Eigen::Matrix<Scalar, kHidden, kHidden> w2 = decltype(w2)::Zero();
  Eigen::Matrix<Scalar, kHidden, 1> b2 = decltype(b2)::Zero();
  Eigen::Matrix<Scalar, 1, kHidden> w3 = decltype(w3)::Zero();
  Scalar b3 = Scalar(0);

  template <typename Other>
  Network<Other> cast() const {
    Network<Other> out;
    out.w1 = w1.template cast<Other>();
    out.b1 = b1.template cast<Other>();
    out.w2 = w2.template cast<Other>();
    out.b2 = b2.template cast<Other>();
    out.w3 = w3.template cast<Other>();
    out.b3 = static_cast<Other>(b3);
    return out;
  }

  // Evaluates every column of `x` into the same column of `y`, unclamped and unfloored. `h1` and
  // `h2` are scratch space (kHidden rows, as many columns as `x`) owned by the caller so that
  // repeated calls allocate nothing. Any Eigen dense storage works: fixed-size matrices for one
  // sample, so sizes are known at compile time, or leftCols() blocks and Maps for a batch. They
  // are taken by forwarding reference because blocks and maps arrive as temporaries.
  template <typename X, typename H1, typename H2, typename Y>
  void forward(const X& x, H1&& h1, H2&& h2, Y&& y) const {
    h1.noalias() = w1 * x;
    h1 = (h1.colwise() + b1).array().tanh().matrix();
    h2.noalias() = w2 * h1;
    h2 = (h2.colwise() + b2).array().tanh().matrix();
    // One dot product per column: a coefficient-wise product is as fast here as Eigen's GEMV
    // kernel, whose row-major variant GCC 12 -O3 warns about inside Eigen.
    y.noalias() = w3.lazyProduct(h2);
    y.array() += b3;
  }
};

}  // namespace eco::emissions
