#include <jointly/evolve/checkpoint.hpp>

#include <jointly/core/error.hpp>

namespace jointly {

Json checkpoint_json(const Optimizer& optimizer, const Json& config, const Json& run) {
  Json j = {{"format", optimizer.format()}, {"config", config}, {"state", optimizer.state_json()}};
  if (!run.is_null()) j["run"] = run;
  return j;
}

Json restore_checkpoint(Optimizer& optimizer, const Json& checkpoint, const std::string& where, const Json& config) {
  const std::string format = optimizer.format();
  const auto tag = checkpoint.is_object() ? checkpoint.find("format") : checkpoint.end();
  if (!checkpoint.is_object() || tag == checkpoint.end() || *tag != format)
    throw InputError(where + ": not a jointly " + optimizer.name() + " checkpoint (no \"format\": \"" + format + "\")");
  require_object(checkpoint, where, {"format", "config", "state", "run"});
  if (required(checkpoint, "config", where) != config)
    throw InputError(where + ": written by a different config or seed; run without --resume, or with the same config");
  optimizer.restore(required(checkpoint, "state", where), key_path(where, "state"));
  return checkpoint.contains("run") ? checkpoint["run"] : Json(nullptr);
}

}  // namespace jointly
