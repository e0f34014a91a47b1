#pragma once
// File and flag helpers shared by the commands: "-" means stdin/stdout, output files are never
// overwritten unless the user passed --force; a cell flag reads "row,col".

#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "twtlkit/mdp/scenario.hpp"

namespace twtlkit::cli {

/// Reads a whole file ("-" = stdin). On failure returns nullopt and sets `error` to a message
/// naming the file.
[[nodiscard]] std::optional<std::string> read_text(const std::string& path, std::string& error);

/// A whole input file as read-only text: memory-mapped for a regular file (no copy, no zero-fill:
/// reading a 48 MB model spent a third of its time filling and copying a std::string), read into
/// memory for stdin ("-"). Move-only; the text lives as long as the object.
class InputText {
 public:
  InputText() = default;
  InputText(InputText&& other) noexcept;
  InputText& operator=(InputText&& other) noexcept;
  InputText(const InputText&) = delete;
  InputText& operator=(const InputText&) = delete;
  ~InputText();
  [[nodiscard]] std::string_view view() const { return view_; }

 private:
  friend std::optional<InputText> read_input(const std::string& path, std::string& error);
  std::string owned_;
  void* map_ = nullptr;
  std::size_t map_size_ = 0;
  std::string_view view_;
};

/// Like read_text, for large inputs (see InputText).
[[nodiscard]] std::optional<InputText> read_input(const std::string& path, std::string& error);

/// Writes `content` to `path` ("-" = stdout). Refuses to replace an existing file unless
/// `overwrite`; returns false with `error` set on any failure.
[[nodiscard]] bool write_text(const std::string& path, const std::string& content, bool overwrite,
                              std::string& error);

/// Replaces `path` with `content` durably and atomically (PATH.tmp, fsync, rename, fsync of the
/// directory): readers and a crash see the old file or the new one, never half of one. Returns
/// false with `error` set on any failure. For checkpoints.
[[nodiscard]] bool write_durable(const std::string& path, const std::string& content,
                                 std::string& error);

/// Checks, before a long computation, that write_text(path, …, overwrite) will not refuse: "-"
/// is always fine; an existing path needs `overwrite` (the same message as write_text); a
/// directory or a missing parent directory is refused too. Writes nothing; the final write still
/// goes through write_text (the file may appear in between).
[[nodiscard]] bool check_writable(const std::string& path, bool overwrite, std::string& error);

/// A JSON value that dump_json writes as the number `text` verbatim: a probability printed by
/// verify::probability_text (full precision, rounded in its sound direction), which nlohmann's own
/// shortest round-trip decimal is not (it may lie above a lower bound). `text` must be a JSON number.
[[nodiscard]] nlohmann::ordered_json json_number_text(const std::string& text);

/// j.dump(indent), with every json_number_text value written as its number.
[[nodiscard]] std::string dump_json(const nlohmann::ordered_json& j, int indent);

/// A grid cell given as "row,col" (or "(row,col)", or "row col"); nullopt when it is not one.
[[nodiscard]] std::optional<mdp::Cell> parse_cell(std::string text);

}  // namespace twtlkit::cli
