// The single-pass model reader (see model_json_fast.hpp). Issue 13 §4: the general reader builds a
// JSON document of a 44 MB model (a million number strings) before reading it; this one reads the
// text once, keeps every name and number as a view into it, and hands numbers to the builder as
// text, so the only per-transition work is two name lookups and two number lookups.
#include "model_json_fast.hpp"

#include <cstring>
#include <string>
#include <vector>

#include "text_index.hpp"

namespace twtlkit::verify::detail {
namespace {

class Scanner {
 public:
  explicit Scanner(std::string_view text) : text_(text) {}

  void skip_blanks() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c != ' ' && c != '\n' && c != '\r' && c != '\t') break;
      ++pos_;
    }
  }
  bool at_end() {
    skip_blanks();
    return pos_ == text_.size();
  }
  /// Consumes `c` (after blanks) if it is next.
  bool take(char c) {
    skip_blanks();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  bool peek(char c) {
    skip_blanks();
    return pos_ < text_.size() && text_[pos_] == c;
  }
  /// A string without escapes, control characters or non-ASCII bytes (the general reader handles
  /// those); its contents as a view.
  std::optional<std::string_view> string() {
    if (!take('"')) return std::nullopt;
    const std::size_t begin = pos_;
    const char* p = text_.data() + pos_;
    const char* const end = text_.data() + text_.size();
    // Eight bytes at a time while they are there: the lowest flagged byte of `special` is the
    // first '"', '\\', control (< 0x20) or non-ASCII (≥ 0x80) byte (the classic zero-byte test:
    // a borrow can only flag bytes above a truly flagged one, so the lowest flag is exact).
    constexpr std::uint64_t ones = 0x0101010101010101ull, highs = 0x8080808080808080ull;
    for (; end - p >= 8; p += 8) {
      std::uint64_t w;
      std::memcpy(&w, p, 8);
      const std::uint64_t quote = w ^ (ones * '"'), backslash = w ^ (ones * '\\');
      const std::uint64_t special = ((quote - ones) & ~quote) | ((backslash - ones) & ~backslash) |
                                    ((w - ones * 0x20) & ~w) | w;
      if (const std::uint64_t flags = special & highs; flags != 0) {
        p += __builtin_ctzll(flags) / 8;  // GCC/Clang builtin, as __int128 elsewhere in verify/
        break;
      }
    }
    if (end - p < 8) {  // the last few bytes of the text, one at a time
      for (; p != end; ++p) {
        const auto c = static_cast<unsigned char>(*p);
        if (static_cast<unsigned char>(c - 0x20) >= 0x60 || c == '"' || c == '\\') break;
      }
    }
    pos_ = static_cast<std::size_t>(p - text_.data());
    if (p == end || *p != '"') return std::nullopt;
    return text_.substr(begin, pos_++ - begin);
  }
  /// Consumes the object key `"literal"` and its ':' if they are next (after blanks).
  template <std::size_t N>
  bool key(const char (&literal)[N]) {
    skip_blanks();
    // '"', the N − 1 letters, '"'
    if (text_.size() - pos_ < N + 1 || text_[pos_] != '"' || text_[pos_ + N] != '"' ||
        std::memcmp(text_.data() + pos_ + 1, literal, N - 1) != 0)
      return false;
    pos_ += N + 1;
    return take(':');
  }
  /// The first character of the key that comes next (after blanks), '\0' at the end.
  char key_letter() {
    skip_blanks();
    return text_.size() - pos_ >= 2 && text_[pos_] == '"' ? text_[pos_ + 1] : '\0';
  }
  /// A JSON number (strict grammar) as its text.
  std::optional<std::string_view> number() {
    skip_blanks();
    const std::size_t begin = pos_;
    auto digits = [&] {
      const std::size_t d = pos_;
      while (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') ++pos_;
      return pos_ - d;
    };
    if (pos_ < text_.size() && text_[pos_] == '-') ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '0') {
      ++pos_;
    } else if (digits() == 0) {
      return std::nullopt;
    }
    if (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      if (digits() == 0) return std::nullopt;
    }
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      if (digits() == 0) return std::nullopt;
    }
    return text_.substr(begin, pos_ - begin);
  }
  /// Skips any JSON value (for "comment"), nesting at most 64 deep.
  bool skip_value(int depth = 0) {
    if (depth > 64) return false;
    skip_blanks();
    if (pos_ >= text_.size()) return false;
    const char c = text_[pos_];
    if (c == '"') return string().has_value();
    if (c == '{' || c == '[') {
      const char close = c == '{' ? '}' : ']';
      ++pos_;
      if (take(close)) return true;
      do {
        if (c == '{' && (!string() || !take(':'))) return false;
        if (!skip_value(depth + 1)) return false;
      } while (take(','));
      return take(close);
    }
    for (std::string_view word : {"true", "false", "null"}) {
      if (text_.substr(pos_, word.size()) == word) {
        pos_ += word.size();
        return true;
      }
    }
    return number().has_value();
  }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
};

/// Reads `[item, item, …]`, calling item() for each; false if malformed or item() fails.
template <typename Item>
bool array(Scanner& in, Item&& item) {
  if (!in.take('[')) return false;
  if (in.take(']')) return true;
  do {
    if (!item()) return false;
  } while (in.take(','));
  return in.take(']');
}

}  // namespace

std::optional<ModelFile> read_model_json_fast(std::string_view text) {
  Scanner in(text);
  std::optional<IntervalModelBuilder> builder;
  ModelType type = ModelType::Idtmc;
  TextIndex index;   // state name → state id
  TextIndex values;  // number text → value id (the builder interns each text once more)
  std::vector<std::string_view> names;
  bool have_states = false, have_goal = false, have_transitions = false, have_comment = false;
  std::optional<std::uint32_t> initial;
  std::vector<bool> goal;

  auto state = [&](std::optional<std::string_view> name) -> std::optional<std::uint32_t> {
    if (!name) return std::nullopt;
    return index.find(*name);
  };
  // A state's transitions are mostly listed together: the last "from" is looked up once.
  std::string_view last_from_name;
  std::optional<std::uint32_t> last_from;
  auto from_state = [&](std::optional<std::string_view> name) -> std::optional<std::uint32_t> {
    if (name && last_from && same_text(*name, last_from_name)) return last_from;
    const auto s = state(name);
    if (s) {
      last_from_name = *name;
      last_from = s;
    }
    return s;
  };
  auto probability = [&]() -> std::optional<std::uint32_t> {
    const auto t = in.peek('"') ? in.string() : in.number();
    if (!t) return std::nullopt;
    if (const auto known = values.find(*t)) return known;
    const auto id = builder->value_text(*t);
    if (id) values.insert(*t, *id);
    return id;
  };
  std::optional<std::uint32_t> no_action;  // the id of the action "" (an interval DTMC's only one)
  std::string_view last_action_name;
  std::uint32_t last_action = 0;
  bool have_last_action = false;
  auto transition = [&]() -> bool {
    if (!in.take('{')) return false;
    std::optional<std::uint32_t> from, to, lo, hi, action;
    auto once = [](std::optional<std::uint32_t>& slot, std::optional<std::uint32_t> v) {
      if (slot || !v) return false;
      slot = v;
      return true;
    };
    do {
      // Dispatch on the key's first letter, then match the whole key in place (five keys per
      // transition: scanning each as a string and comparing it afterwards cost twice as much).
      bool ok = false;
      switch (in.key_letter()) {
        case 'f': ok = in.key("from") && once(from, from_state(in.string())); break;
        case 't': ok = in.key("to") && once(to, state(in.string())); break;
        case 'l': ok = in.key("lower") && once(lo, probability()); break;
        case 'u': ok = in.key("upper") && once(hi, probability()); break;
        case 'a':
          if (type == ModelType::Imdp && in.key("action")) {
            const auto a = in.string();
            if (a && (!have_last_action || !same_text(*a, last_action_name))) {  // consecutive ones mostly share it
              last_action_name = *a;
              have_last_action = true;
              last_action = builder->action(*a);
            }
            ok = a && once(action, last_action);
          }
          break;
        default: break;
      }
      if (!ok) return false;
    } while (in.take(','));
    if (!in.take('}') || !from || !to || !lo || !hi) return false;
    if (type == ModelType::Imdp && !action) return false;
    // "" is interned at the end of the first transition, as it always was (action ids unchanged).
    if (!no_action) no_action = builder->action("");
    builder->add_transition(ModelState(*from), action ? *action : *no_action, ModelState(*to), *lo, *hi);
    return true;
  };

  if (!in.take('{')) return std::nullopt;
  do {
    const auto key = in.string();
    if (!key || !in.take(':')) return std::nullopt;
    if (*key == "model_type" && !builder) {
      const auto t = in.string();
      if (t == "idtmc") type = ModelType::Idtmc;
      else if (t == "imdp") type = ModelType::Imdp;
      else return std::nullopt;
      builder.emplace(type);
    } else if (*key == "states" && builder && !have_states) {
      const bool ok = array(in, [&] {
        const auto name = in.string();
        if (!name || name->empty() || names.size() >= 50'000'000) return false;
        if (!index.insert(*name, static_cast<std::uint32_t>(names.size()))) return false;
        names.push_back(*name);
        return true;
      });
      if (!ok || names.empty()) return std::nullopt;
      // A transition takes at least ~48 bytes of JSON: reserving by that bound avoids regrowing a
      // million-entry array (the untouched tail of the reservation costs no memory).
      builder->reserve(names.size(), text.size() / 48);
      for (const auto name : names) builder->add_state(std::string(name));
      goal.assign(names.size(), false);
      have_states = true;
    } else if (*key == "initial" && have_states && !initial) {
      initial = state(in.string());
      if (!initial) return std::nullopt;
    } else if (*key == "goal" && have_states && !have_goal) {
      const bool ok = array(in, [&] {
        const auto s = state(in.string());
        if (s) goal[*s] = true;
        return s.has_value();
      });
      if (!ok) return std::nullopt;
      have_goal = true;
    } else if (*key == "transitions" && have_states && !have_transitions) {
      if (!array(in, transition)) return std::nullopt;
      have_transitions = true;
    } else if (*key == "comment" && !have_comment) {
      if (!in.skip_value()) return std::nullopt;
      have_comment = true;
    } else {
      return std::nullopt;  // unknown, repeated or out-of-order field
    }
  } while (in.take(','));
  if (!in.take('}') || !in.at_end()) return std::nullopt;
  if (!have_goal || !have_transitions || !initial) return std::nullopt;

  BuildResult built = builder->build();
  if (!built.model) return std::nullopt;
  ModelFile out;
  out.model = std::move(*built.model);
  out.initial = ModelState(*initial);
  out.goal = std::move(goal);
  return out;
}

}  // namespace twtlkit::verify::detail
