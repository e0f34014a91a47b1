#pragma once
// Reading and writing explicit interval models as JSON (the `twtlkit verify MODEL.json` format):
//   {"model_type": "idtmc" | "imdp", "states": [str…], "initial": str, "goal": [str…],
//    "transitions": [{"from": str, "to": str, "lower": num|str, "upper": num|str,
//                     "action": str (imdp only)}…]}
// Probabilities are numbers, decimal strings or "p/q" and are read EXACTLY (the number's source
// text, never the double nearest to it). Every problem is a located diagnostic
// (file:line:col of the offending value, or of its transition); interval rows are validated by
// IntervalModelBuilder (which row is wrong is named). Reading is O(text) plus the builder's
// O(T log T).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "twtlkit/logic/diagnostic.hpp"
#include "twtlkit/verify/interval_model.hpp"

namespace twtlkit::verify {

/// A parsed model file: the model and its reachability question.
struct ModelFile {
  IntervalModel model;
  ModelState initial;
  std::vector<bool> goal;  ///< one entry per state
};

struct ModelReadResult {
  std::optional<ModelFile> file;  ///< set when there are no errors
  logic::Diagnostics diagnostics;
};

/// Parses a model file; `file_name` is used in the diagnostics.
[[nodiscard]] ModelReadResult read_model_json(std::string_view text, const std::string& file_name);

/// Writes the model in the same format (one transition per line, exact endpoints as "p/q"
/// strings). `initial` may be invalid() to leave the field out (certificates list initial states
/// separately).
[[nodiscard]] std::string write_model_json(const IntervalModel& model, ModelState initial,
                                           const std::vector<bool>& goal, int indent = 0);

}  // namespace twtlkit::verify
