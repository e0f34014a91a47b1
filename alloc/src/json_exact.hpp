#pragma once
// Private: JSON parsing that keeps the literal text of numbers (shared by the instance reader and the
// certificate auditor). Floating-point literals become strings prefixed with kNumberMark.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "twtlkit/alloc/problem.hpp"

namespace twtlkit::alloc::detail {

inline constexpr const char* kNumberMark = "\x01";

struct JsonParse {
  bool ok = true;
  nlohmann::json value;
  std::string error;
  std::uint32_t line = 0, column = 0;
  bool too_deep = false;  ///< well-formed so far, but past the nesting limit (not a syntax error)
};

/// Parses JSON, rejecting duplicate keys; floats keep their text (marked strings).
[[nodiscard]] JsonParse parse_json_exact(std::string_view text);

/// The diagnostic text of a failed parse: "malformed JSON: …" for a syntax error (the CLI's exit
/// 2), "JSON too deeply nested: …" past the depth limit (exit 1, as the verify module's reader).
[[nodiscard]] inline std::string json_error_message(const JsonParse& p) {
  return (p.too_deep ? "JSON too deeply nested: " : "malformed JSON: ") + p.error;
}

/// A number (integer literal, float literal, or string with exact decimal / "p/q" text).
[[nodiscard]] std::optional<ExactValue> exact_number(const nlohmann::json& j, const std::string& where, std::string& error);
/// A string that is not a marked number.
[[nodiscard]] std::optional<std::string> plain_string(const nlohmann::json& j, const std::string& where, std::string& error);
/// A non-negative integer.
[[nodiscard]] std::optional<std::uint64_t> count(const nlohmann::json& j, const std::string& where, std::string& error);
/// One provenance entry as JSON (null for unknown).
[[nodiscard]] nlohmann::json provenance_json(const Provenance& prov);
/// Reads one provenance entry (null → monostate); nullopt with `error` set on bad input.
[[nodiscard]] std::optional<Provenance> read_provenance(const nlohmann::json& j, const std::string& where, std::string& error);
/// dump() that writes marked strings back as raw number literals.
[[nodiscard]] std::string exact_json_dump(const nlohmann::json& j, int indent);
/// The same on text already dumped (of an ordered_json, say): every marked string becomes the
/// number literal it carries.
[[nodiscard]] std::string unmark_numbers(const std::string& dumped);

}  // namespace twtlkit::alloc::detail
