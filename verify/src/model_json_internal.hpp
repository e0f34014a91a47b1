#pragma once
// Private: the model-object reader shared by read_model_json and the certificate audit.
#include <string>
#include <string_view>

#include "json_reader.hpp"
#include "twtlkit/verify/model_json.hpp"

namespace twtlkit::verify::detail {

/// Reads the model object at `pointer` of `parsed` ("" = the document). With `need_initial`
/// the "initial" field is required, otherwise it is optional (and initial is invalid() if absent).
ModelReadResult read_model_object(const ParsedJson& parsed, std::string_view text,
                                  const std::string& file, const std::string& pointer,
                                  bool need_initial);

}  // namespace twtlkit::verify::detail
