// JSON reading with exact numbers and source offsets (see json_reader.hpp).
#include "json_reader.hpp"

#include "twtlkit/logic/counting_iterator.hpp"

#include <iterator>
#include <vector>

namespace twtlkit::verify::detail {
namespace {

using nlohmann::json;

using logic::CountingIterator;

std::string escape_pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

class Builder : public nlohmann::json_sax<json> {
 public:
  /// offsets: where to record every value's offset, or nullptr (no offsets kept).
  Builder(ParsedJson& out, const std::size_t& position, std::string_view text,
          JsonOffsets* offsets)
      : out_(out), position_(position), text_(text), offsets_(offsets) {}

  bool null() override { return put(json(nullptr)); }
  bool boolean(bool v) override { return put(json(v)); }
  bool number_integer(number_integer_t v) override { return put(number(std::to_string(v))); }
  bool number_unsigned(number_unsigned_t v) override { return put(number(std::to_string(v))); }
  bool number_float(number_float_t, const string_t& s) override { return put(number(s)); }
  bool string(string_t& v) override { return put(json(std::move(v))); }
  bool binary(binary_t&) override { return put(json(nullptr)); }
  bool start_object(std::size_t) override { return open(json::object()); }
  bool key(string_t& k) override {
    key_ = k;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(json::array()); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& e) override {
    error_position_ = position;
    error_ = e.what();
    return false;
  }

  std::size_t error_position_ = 0;
  std::string error_;
  bool too_deep_ = false;

 private:
  static json number(const std::string& s) { return json(std::string(1, '\0') + s); }

  static bool number_char(char c) {
    return (c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-';
  }

  // Offset of the START of the token that just ended. The lexer has read up to position_ (one
  // character past a number, as it needs a lookahead); step back to the token's first character.
  std::size_t token_offset() const {
    if (text_.empty()) return 0;
    std::size_t p = position_ == 0 ? 0 : position_ - 1;
    if (p >= text_.size()) p = text_.size() - 1;
    if (!number_char(text_[p]) && text_[p] != '"' && p > 0 && number_char(text_[p - 1])) --p;
    if (text_[p] == '"' && p > 0) {
      // Closing quote of a string: find the opening quote (skipping escaped quotes).
      std::size_t q = p;
      while (q > 0) {
        --q;
        if (text_[q] != '"') continue;
        std::size_t backslashes = 0;
        while (q >= backslashes + 1 && text_[q - backslashes - 1] == '\\') ++backslashes;
        if (backslashes % 2 == 0) return q;
      }
      return p;
    }
    while (p > 0 && number_char(text_[p]) && number_char(text_[p - 1])) --p;
    return p;
  }

  // Records the offset of the value being inserted; returns its id in the offset tree.
  std::uint32_t record() {
    if (offsets_ == nullptr) return 0;
    const auto id = static_cast<std::uint32_t>(offsets_->offset.size());
    offsets_->offset.push_back(token_offset());
    if (!stack_.empty()) {
      const Frame& top = stack_.back();
      const std::string token = top.value->is_array() ? std::to_string(top.value->size())
                                                      : escape_pointer_token(key_);
      offsets_->children.emplace(std::to_string(top.id) + "/" + token, id);
    }
    return id;
  }

  json* insert(json v) {
    if (stack_.empty()) {
      out_.doc = std::move(v);
      return &out_.doc;
    }
    json& parent = *stack_.back().value;
    if (parent.is_array()) {
      parent.push_back(std::move(v));
      return &parent.back();
    }
    parent[key_] = std::move(v);
    return &parent[key_];
  }

  bool put(json v) {
    record();
    insert(std::move(v));
    return true;
  }
  bool open(json v) {
    if (stack_.size() >= kMaxJsonDepth) {
      too_deep_ = true;
      error_position_ = position_;
      error_ = "arrays and objects nested deeper than " + std::to_string(kMaxJsonDepth) +
               " levels";
      return false;
    }
    const std::uint32_t id = record();
    json* where = insert(std::move(v));
    stack_.push_back(Frame{where, id});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }

  struct Frame {
    json* value;
    std::uint32_t id;  ///< in the offset tree (0 when no offsets are kept)
  };
  ParsedJson& out_;
  const std::size_t& position_;
  std::string_view text_;
  JsonOffsets* offsets_;
  std::vector<Frame> stack_;
  std::string key_;
};

std::pair<std::uint32_t, std::uint32_t> line_col(std::string_view text, std::size_t offset) {
  std::uint32_t line = 1, col = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

/// Offsets of every value (the second pass of located()).
JsonOffsets all_offsets(std::string_view text) {
  ParsedJson scratch;
  JsonOffsets offsets;
  std::size_t position = 0;
  Builder builder(scratch, position, text, &offsets);
  CountingIterator first{text.data(), text.data(), &position};
  CountingIterator last{text.data() + text.size(), text.data(), nullptr};
  (void)json::sax_parse(first, last, &builder);  // on a syntax error: the offsets read so far
  return offsets;
}

// Finds the top-level member `key` and stops; depth counts open containers.
class TopLevelString : public nlohmann::json_sax<json> {
 public:
  explicit TopLevelString(const std::string& key) : key_(key) {}
  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t& v) override {
    if (depth_ == 1 && matched_) {
      result = v;
      return false;  // found: stop reading
    }
    return value();
  }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(); }
  bool key(string_t& k) override {
    matched_ = depth_ == 1 && k == key_;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return depth_ == 0 ? false : open(); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }
  std::optional<std::string> result;

 private:
  bool value() { return !(depth_ == 1 && matched_); }  // the member exists but is not a string: stop
  bool open() {
    if (depth_ == 1 && matched_) return false;
    ++depth_;
    return true;
  }
  bool close() {
    --depth_;
    return depth_ > 0;
  }
  const std::string& key_;
  int depth_ = 0;
  bool matched_ = false;
};

}  // namespace

std::optional<std::string> top_level_string(std::string_view text, const std::string& key) {
  TopLevelString handler(key);
  (void)json::sax_parse(text.begin(), text.end(), &handler);
  return handler.result;
}

std::optional<ParsedJson> parse_json(std::string_view text, const std::string& file,
                                     logic::Diagnostics& diagnostics) {
  ParsedJson parsed;
  if (text.size() > kMaxJsonBytes) {
    logic::Diagnostic d;
    d.where = {file, 0, 0};
    d.message = "JSON text of " + std::to_string(text.size()) + " bytes, more than the " +
                std::to_string(kMaxJsonBytes) + " allowed";
    diagnostics.push_back(std::move(d));
    return std::nullopt;
  }
  std::size_t position = 0;
  Builder builder(parsed, position, text, nullptr);
  CountingIterator first{text.data(), text.data(), &position};
  CountingIterator last{text.data() + text.size(), text.data(), nullptr};
  const bool ok = json::sax_parse(first, last, &builder);
  if (!ok) {
    const std::size_t off = builder.error_position_ == 0 ? 0 : builder.error_position_ - 1;
    const auto [line, col] = line_col(text, off);
    logic::Diagnostic d;
    d.where = {file, line, col};
    // nlohmann's message starts with "[json.exception.parse_error.101] parse error at line…".
    std::string msg = builder.error_;
    if (builder.too_deep_) {
      d.message = "JSON too deeply nested: " + msg;
    } else {
      if (const auto colon = msg.find(": "); colon != std::string::npos) msg = msg.substr(colon + 2);
      d.message = "malformed JSON: " + msg;
    }
    d.source_line = logic::line_of(text, line);
    diagnostics.push_back(std::move(d));
    return std::nullopt;
  }
  return parsed;
}

bool is_number(const json& v) {
  return v.is_string() && !v.get_ref<const std::string&>().empty() &&
         v.get_ref<const std::string&>()[0] == '\0';
}

std::optional<std::string> number_or_string_text(const json& v) {
  if (!v.is_string()) return std::nullopt;
  const auto& s = v.get_ref<const std::string&>();
  if (is_number(v)) return s.substr(1);
  return s;
}

std::optional<std::string> string_value(const json& v) {
  if (!v.is_string() || is_number(v)) return std::nullopt;
  return v.get<std::string>();
}

std::optional<std::uint64_t> unsigned_value(const json& v) {
  if (!is_number(v)) return std::nullopt;
  const std::string s = v.get_ref<const std::string&>().substr(1);
  if (s.empty() || s.size() > 18) return std::nullopt;
  std::uint64_t x = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return std::nullopt;
    x = x * 10 + static_cast<std::uint64_t>(c - '0');
  }
  return x;
}

logic::Diagnostic located(const ParsedJson& parsed, std::string_view text, const std::string& file,
                          const std::string& pointer, std::string message, std::string expected) {
  if (!parsed.offsets) parsed.offsets = all_offsets(text);
  const JsonOffsets& offsets = *parsed.offsets;
  // Walk the pointer's tokens down the offset tree as far as they lead (the nearest parent of a
  // value that does not exist).
  std::optional<std::size_t> found;
  if (!offsets.offset.empty()) {
    std::uint32_t id = 0;
    found = offsets.offset[0];
    std::size_t from = pointer.empty() ? std::string::npos : 1;
    while (from != std::string::npos && from <= pointer.size()) {
      const std::size_t slash = pointer.find('/', from);
      const std::string token = pointer.substr(from, slash == std::string::npos ? std::string::npos : slash - from);
      const auto it = offsets.children.find(std::to_string(id) + "/" + token);
      if (it == offsets.children.end()) break;
      id = it->second;
      found = offsets.offset[id];
      from = slash == std::string::npos ? std::string::npos : slash + 1;
    }
  }
  logic::Diagnostic d;
  d.message = std::move(message);
  d.expected = std::move(expected);
  d.where.file = file;
  if (found) {
    const auto [line, col] = line_col(text, *found);
    d.where.line = line;
    d.where.column = col;
    d.source_line = logic::line_of(text, line);
  }
  return d;
}

}  // namespace twtlkit::verify::detail
