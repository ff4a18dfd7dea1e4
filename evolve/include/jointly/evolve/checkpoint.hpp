// Checkpoints: an optimiser's state with the config of the run that made it,
// {"format": optimizer.format(), "config": config, "state": optimizer.state_json()}, and what the
// run around the optimiser keeps ("run", when it keeps anything).
#pragma once

#include <jointly/evolve/optimizer.hpp>

#include <string>

namespace jointly {

Json checkpoint_json(const Optimizer& optimizer, const Json& config, const Json& run = nullptr);

// Validated in full before the optimiser continues from it: the format tag, the same `config`,
// then the state (Optimizer::restore). Anything else is an InputError naming `where` and the key.
// Returns the "run" part (null when there is none) for the caller to validate.
Json restore_checkpoint(Optimizer& optimizer, const Json& checkpoint, const std::string& where, const Json& config);

}  // namespace jointly
