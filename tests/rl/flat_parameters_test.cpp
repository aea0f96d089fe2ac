#include "rl/flat_parameters.hpp"

#include <gtest/gtest.h>

namespace rl {
namespace {

TEST(FlatParameters_Unit, ParametersAreViewsAndSnapshotsRestoreThem) {
  torch::manual_seed(1);
  torch::nn::Linear layer(3, 2);
  FlatParameters flat(*layer);
  ASSERT_EQ(flat.size(), 3 * 2 + 2);
  const auto input = torch::randn({4, 3});
  const auto before = layer->forward(input).detach();
  const auto snapshot = flat.snapshot();
  {
    torch::NoGradGuard no_grad;
    flat.values().add_(1.0);  // the layer's weights move with the flat tensor
  }
  EXPECT_FALSE(torch::allclose(layer->forward(input), before));
  flat.restore(snapshot);
  EXPECT_TRUE(torch::equal(layer->forward(input).detach(), before));
  EXPECT_THROW(flat.restore(torch::zeros({3})), std::invalid_argument);
  EXPECT_THROW(flat.restore(torch::Tensor()), std::invalid_argument);
}

// What every agent's training rests on, pinned so that a LibTorch upgrade that
// changes it fails here rather than silently stopping learning: backward lands
// in the flat gradient, a torch::optim step over the flat tensor moves the
// module's own parameters, and zeroing in place keeps the two connected.
TEST(FlatParameters_Unit, AnOptimizerStepMovesTheModulesParameters) {
  torch::manual_seed(2);
  torch::nn::Sequential net(torch::nn::Linear(3, 4), torch::nn::Tanh(), torch::nn::Linear(4, 1));
  FlatParameters flat(*net);
  torch::optim::Adam adam(std::vector<torch::Tensor>{flat.values()},
                          torch::optim::AdamOptions(0.1));
  const auto input = torch::randn({8, 3});
  for (int step = 0; step < 2; ++step) {
    std::vector<torch::Tensor> before;
    for (const auto& p : net->parameters()) before.push_back(p.detach().clone());
    flat.zero_grad();
    net->forward(input).pow(2).mean().backward();
    ASSERT_GT(flat.gradients().abs().sum().item<double>(), 0.0) << "step " << step;
    for (const auto& p : net->parameters()) {
      ASSERT_TRUE(p.grad().defined());
      EXPECT_EQ(p.grad().data_ptr<float>() - flat.gradients().data_ptr<float>() >= 0, true);
      EXPECT_LT(p.grad().data_ptr<float>() - flat.gradients().data_ptr<float>(), flat.size())
          << "the module's gradient is a view of the flat one";
    }
    adam.step();
    const auto after = net->parameters();
    for (std::size_t i = 0; i < after.size(); ++i) {
      EXPECT_FALSE(torch::equal(after[i].detach(), before[i])) << "parameter " << i;
    }
  }
}

}  // namespace
}  // namespace rl
