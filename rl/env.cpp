#include "rl/env.hpp"

namespace rl {

void AnyEnv::check_can_step() const {
  if (!has_reset_) throw ResetNeeded(name_ + ": step() called before reset()");
  if (needs_reset_) {
    throw ResetNeeded(name_ + ": step() called after the episode ended; call reset() first");
  }
}

}  // namespace rl
