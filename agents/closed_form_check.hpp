#pragma once
// The guard an agent puts on its closed-form gradients: its first update takes
// the gradients both ways and keeps the closed form only if it agrees with
// autograd. Sac and Td3 use it (agents/actor_critic/), each with its own
// closed form of its built-in networks and losses.

#include <functional>
#include <string_view>

#include "rl/flat_parameters.hpp"

namespace rl {

/// Where an agent stands with its closed form. kUntried: its next updates
/// compare the closed form with autograd; kOn: the comparison passed and the
/// closed form trains; kOff: autograd trains (no closed form for these
/// networks, switched off, or a comparison failed).
enum class ClosedFormState { kOff = 0, kUntried = 1, kOn = 2 };

/// Whether `closed_form` writes into `flat`'s gradients what autograd left
/// there (autograd's are put back, so the update stays autograd's). Float
/// rounding makes the two differ by about 1e-6 of the largest entry; a
/// difference above 1e-4 of it is reported on stderr, naming `agent` and
/// `what`, as a bug in the closed form.
bool closed_form_agrees(FlatParameters& flat, std::string_view agent, std::string_view what,
                        const std::function<void()>& closed_form);

/// The state as a checkpoint's state line holds it; throws
/// std::runtime_error naming `source` for a number that is not one.
ClosedFormState closed_form_state_from(int saved, std::string_view source);

}  // namespace rl
