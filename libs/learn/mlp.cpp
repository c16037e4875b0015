#include "learn/mlp.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "learn/normal.hpp"

namespace eco::learn {
namespace {

Eigen::MatrixXf normal_matrix(Eigen::Index rows, Eigen::Index cols, NormalSampler& normal) {
  Eigen::MatrixXf m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = static_cast<float>(normal.next());
  }
  return m;
}

// An (out x in) matrix whose rows (out <= in) or columns (out > in) are orthonormal, drawn
// uniformly by the QR decomposition of a normal matrix with the signs of R's diagonal folded in.
Eigen::MatrixXf orthogonal_matrix(int out, int in, NormalSampler& normal) {
  const int tall = std::max(out, in);
  const int wide = std::min(out, in);
  const Eigen::MatrixXd a = normal_matrix(tall, wide, normal).cast<double>();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(tall, wide);
  const Eigen::MatrixXd r = qr.matrixQR().topRows(wide).triangularView<Eigen::Upper>();
  for (int k = 0; k < wide; ++k) {
    if (r(k, k) < 0) q.col(k) *= -1.0;
  }
  const Eigen::MatrixXf qf = q.cast<float>();
  return out >= in ? qf : Eigen::MatrixXf(qf.transpose());
}

void check_sizes(const std::vector<int>& sizes) {
  if (sizes.size() < 2) throw std::invalid_argument("an MLP needs an input and an output layer");
  for (int s : sizes) {
    if (s < 1) throw std::invalid_argument("MLP layer sizes must be positive");
  }
}

}  // namespace

Eigen::Index mlp_parameter_count(const std::vector<int>& layer_sizes) {
  Eigen::Index n = 0;
  for (std::size_t l = 0; l + 1 < layer_sizes.size(); ++l) {
    n += static_cast<Eigen::Index>(layer_sizes[l + 1]) * (layer_sizes[l] + 1);
  }
  return n;
}

Mlp::Mlp(std::vector<int> layer_sizes, const MlpInit& init, std::uint64_t seed)
    : sizes_(std::move(layer_sizes)) {
  check_sizes(sizes_);
  params_ = Eigen::VectorXf::Zero(mlp_parameter_count(sizes_));
  NormalSampler normal(seed);
  Eigen::Index offset = 0;
  const std::size_t layer_count = sizes_.size() - 1;
  for (std::size_t l = 0; l < layer_count; ++l) {
    offsets_.push_back(offset);
    const int in = sizes_[l];
    const int out = sizes_[l + 1];
    const bool last = l + 1 == layer_count;
    const float gain = last ? init.output_gain : init.hidden_gain;
    Eigen::Map<Eigen::MatrixXf> w(params_.data() + offset, out, in);
    if (last && init.zero_output_layer) {
      w.setZero();
    } else if (init.scheme == InitScheme::orthogonal) {
      w = gain * orthogonal_matrix(out, in, normal);
    } else {
      w = (gain / std::sqrt(static_cast<float>(in))) * normal_matrix(out, in, normal);
    }
    offset += static_cast<Eigen::Index>(out) * (in + 1);  // biases stay 0
  }
}

Eigen::Map<const Eigen::MatrixXf> Mlp::weights(std::size_t layer) const {
  return {params_.data() + offsets_[layer], sizes_[layer + 1], sizes_[layer]};
}

Eigen::Map<const Eigen::VectorXf> Mlp::bias(std::size_t layer) const {
  return {params_.data() + offsets_[layer] +
              static_cast<Eigen::Index>(sizes_[layer + 1]) * sizes_[layer],
          sizes_[layer + 1]};
}

void Mlp::set_parameters(const Eigen::Ref<const Eigen::VectorXf>& flat) {
  if (flat.size() != params_.size()) {
    throw std::invalid_argument("MLP expects " + std::to_string(params_.size()) +
                                " parameters, got " + std::to_string(flat.size()));
  }
  if (!flat.allFinite()) throw std::invalid_argument("MLP parameters must be finite");
  params_ = flat;
}

void Mlp::forward(const Eigen::Ref<const Eigen::MatrixXf>& input, MlpActivations& acts) const {
  if (input.rows() != input_size()) {
    throw std::invalid_argument("MLP input has " + std::to_string(input.rows()) +
                                " rows, expected " + std::to_string(input_size()));
  }
  const std::size_t layer_count = sizes_.size() - 1;
  acts.layers.resize(layer_count + 1);
  acts.layers[0] = input;
  for (std::size_t l = 0; l < layer_count; ++l) {
    Eigen::MatrixXf& y = acts.layers[l + 1];
    y.noalias() = weights(l) * acts.layers[l];
    y.colwise() += bias(l);
    if (l + 1 < layer_count) y = y.array().tanh();
  }
}

void Mlp::backward(MlpActivations& acts, const Eigen::Ref<const Eigen::MatrixXf>& output_grad,
                   Eigen::Ref<Eigen::VectorXf> param_grad, Eigen::MatrixXf* input_grad) const {
  if (param_grad.size() != params_.size()) {
    throw std::invalid_argument("MLP gradient has the wrong length");
  }
  if (output_grad.rows() != output_size() || output_grad.cols() != acts.output().cols()) {
    throw std::invalid_argument("MLP output gradient does not match the forward batch");
  }
  acts.delta = output_grad;
  for (std::size_t l = sizes_.size() - 1; l-- > 0;) {
    const Eigen::Index rows = sizes_[l + 1];
    const Eigen::Index cols = sizes_[l];
    Eigen::Map<Eigen::MatrixXf> dw(param_grad.data() + offsets_[l], rows, cols);
    Eigen::Map<Eigen::VectorXf> db(param_grad.data() + offsets_[l] + rows * cols, rows);
    dw.noalias() += acts.delta * acts.layers[l].transpose();
    db += acts.delta.rowwise().sum();
    if (l == 0 && input_grad == nullptr) break;
    acts.delta_next.noalias() = weights(l).transpose() * acts.delta;
    if (l > 0) {
      // Layer l's values are tanh outputs h, and d tanh = 1 - h^2.
      acts.delta_next.array() *= 1.0f - acts.layers[l].array().square();
    }
    acts.delta.swap(acts.delta_next);
  }
  if (input_grad != nullptr) *input_grad = acts.delta;
}

MlpWorkspace Mlp::make_workspace() const {
  MlpWorkspace ws;
  for (int s : sizes_) ws.layers.emplace_back(Eigen::VectorXf::Zero(s));
  return ws;
}

const Eigen::VectorXf& Mlp::forward_one(const Eigen::Ref<const Eigen::VectorXf>& input,
                                        MlpWorkspace& ws) const {
  if (input.size() != input_size() || ws.layers.size() != sizes_.size()) {
    throw std::invalid_argument("MLP input or workspace does not match the network");
  }
  ws.layers[0] = input;  // same size, so no allocation
  const std::size_t layer_count = sizes_.size() - 1;
  for (std::size_t l = 0; l < layer_count; ++l) {
    Eigen::VectorXf& y = ws.layers[l + 1];
    y.noalias() = weights(l) * ws.layers[l];
    y += bias(l);
    if (l + 1 < layer_count) y = y.array().tanh();
  }
  return ws.layers.back();
}

}  // namespace eco::learn
