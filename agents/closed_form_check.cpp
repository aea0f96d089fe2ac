#include "agents/closed_form_check.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace rl {

bool closed_form_agrees(FlatParameters& flat, std::string_view agent, std::string_view what,
                        const std::function<void()>& closed_form) {
  torch::NoGradGuard no_grad;
  const auto by_autograd = flat.gradients().clone();
  closed_form();
  const double scale = by_autograd.abs().max().item<double>();
  const double difference = (flat.gradients() - by_autograd).abs().max().item<double>();
  flat.gradients().copy_(by_autograd);
  if (difference <= 1e-4 * scale + 1e-9) return true;
  fmt::print(stderr,
             "{}: the closed-form {} gradient differs from autograd's by up to {:.3g} (largest "
             "entry {:.3g}); training through autograd\n",
             agent, what, difference, scale);
  return false;
}

ClosedFormState read_closed_form_state(std::istream& line, bool available,
                                       std::string_view source) {
  int saved = -1;
  line >> saved;
  if (saved < 0 || saved > 2) {
    throw std::runtime_error(
        fmt::format("{}: the closed-form state {} is not 0, 1 or 2", source, saved));
  }
  return available ? static_cast<ClosedFormState>(saved) : ClosedFormState::kOff;
}

}  // namespace rl
