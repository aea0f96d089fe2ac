#pragma once
// The guard an agent puts on its closed-form gradients: its first update takes
// the gradients both ways and keeps the closed form only if it agrees with
// autograd. Sac and Td3 use it (agents/actor_critic/), each with its own
// closed form of its built-in networks and losses.

#include <functional>
#include <istream>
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

/// The state a checkpoint's state line holds (an int, read from `line`) for
/// an agent that has a closed form for its networks (`available`; kOff
/// otherwise). A run saved before its comparison was done compares on its
/// next updates. Throws std::runtime_error naming `source` for a number that
/// is not a state.
ClosedFormState read_closed_form_state(std::istream& line, bool available, std::string_view source);

}  // namespace rl
