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

}  // namespace
}  // namespace rl
