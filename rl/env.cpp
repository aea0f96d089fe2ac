#include "rl/env.hpp"

#include <istream>
#include <ostream>

namespace rl {

void AnyEnv::check_can_step() const {
  if (!has_reset_) throw ResetNeeded(name_ + ": step() called before reset()");
  if (needs_reset_) {
    throw ResetNeeded(name_ + ": step() called after the episode ended; call reset() first");
  }
}

void AnyEnv::save(std::ostream& out) const {
  out << "env " << name_ << ' ' << needs_reset_ << ' ' << has_reset_ << '\n';
  save_state(out);
}

void AnyEnv::load(std::istream& in) {
  std::string tag, name;
  bool needs_reset = true, has_reset = false;
  if (!(in >> tag >> name >> needs_reset >> has_reset) || tag != "env" || name != name_) {
    throw std::runtime_error(name_ + ": saved env state is malformed or belongs to " + name);
  }
  load_state(in);
  if (!in) throw std::runtime_error(name_ + ": saved env state is malformed");
  needs_reset_ = needs_reset;
  has_reset_ = has_reset;
}

}  // namespace rl
