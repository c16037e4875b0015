#pragma once
// A small fully connected network in float32: tanh hidden layers, linear output. Samples are
// the columns of a matrix (Eigen is column-major, so one sample is contiguous and a minibatch
// forward pass is one matrix-matrix product per layer). All weights and biases live in one flat
// vector, layer by layer (weights column-major, then biases), so they can be published, hashed,
// optimised and hot-swapped as a whole.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace eco::learn {

enum class InitScheme {
  orthogonal,  // orthogonal rows or columns scaled by the gain (the usual PPO choice)
  scaled,      // i.i.d. normal with standard deviation gain / sqrt(fan_in)
};

struct MlpInit {
  InitScheme scheme = InitScheme::orthogonal;
  float hidden_gain = 1.41421356f;  // sqrt(2) for tanh layers
  float output_gain = 1.0f;
  // Starts the output at exactly 0 for every input: the residual of MRTL must not move the
  // nominal controller before it has learned anything.
  bool zero_output_layer = false;
};

// The intermediate values of one batch forward pass, kept for the backward pass. Reused across
// calls: matrices only reallocate when the batch size changes.
struct MlpActivations {
  std::vector<Eigen::MatrixXf> layers;  // layers[0] = input, layers.back() = output
  Eigen::MatrixXf delta;                // backward scratch
  Eigen::MatrixXf delta_next;
  const Eigen::MatrixXf& output() const { return layers.back(); }
};

// Preallocated buffers for single-sample inference, which then never allocates.
struct MlpWorkspace {
  std::vector<Eigen::VectorXf> layers;
};

class Mlp {
 public:
  // `layer_sizes` = {inputs, hidden..., outputs}; at least an input and an output layer.
  Mlp(std::vector<int> layer_sizes, const MlpInit& init, std::uint64_t seed);

  const std::vector<int>& layer_sizes() const { return sizes_; }
  int input_size() const { return sizes_.front(); }
  int output_size() const { return sizes_.back(); }
  Eigen::Index parameter_count() const { return params_.size(); }

  const Eigen::VectorXf& parameters() const { return params_; }
  // Throws std::invalid_argument on a wrong length or a non-finite value.
  void set_parameters(const Eigen::Ref<const Eigen::VectorXf>& flat);

  // input: input_size x N; fills `acts` (output: output_size x N).
  void forward(const Eigen::Ref<const Eigen::MatrixXf>& input, MlpActivations& acts) const;
  // Adds dLoss/dparameters to `param_grad` (same layout as parameters()) for the batch that
  // filled `acts`, given dLoss/doutput (output_size x N). If `input_grad` is given it receives
  // dLoss/dinput.
  void backward(MlpActivations& acts, const Eigen::Ref<const Eigen::MatrixXf>& output_grad,
                Eigen::Ref<Eigen::VectorXf> param_grad,
                Eigen::MatrixXf* input_grad = nullptr) const;

  MlpWorkspace make_workspace() const;
  // One sample without allocating; the result lives in `ws` until its next use.
  const Eigen::VectorXf& forward_one(const Eigen::Ref<const Eigen::VectorXf>& input,
                                     MlpWorkspace& ws) const;

 private:
  Eigen::Map<const Eigen::MatrixXf> weights(std::size_t layer) const;
  Eigen::Map<const Eigen::VectorXf> bias(std::size_t layer) const;

  std::vector<int> sizes_;
  std::vector<Eigen::Index> offsets_;  // start of each layer's weights in params_
  Eigen::VectorXf params_;
};

// Number of parameters of an MLP with these layer sizes.
Eigen::Index mlp_parameter_count(const std::vector<int>& layer_sizes);

}  // namespace eco::learn
