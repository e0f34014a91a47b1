// Storm DRN export and import of interval models (see drn.hpp).
#include "twtlkit/verify/drn.hpp"

#include <charconv>
#include <sstream>

#include "rational.hpp"
#include "text_index.hpp"

namespace twtlkit::verify {

std::string exact_decimal_or_fraction(const ExactNumber& value) {
  using FT = CGAL::Fraction_traits<detail::Rational>;
  const detail::Rational q = detail::from_text(value.text);
  FT::Numerator_type num;
  FT::Denominator_type den;
  FT::Decompose()(q, num, den);
  if (den < FT::Denominator_type(0)) den = -den;
  // A finite decimal exists iff the denominator is 2^a · 5^b; it has max(a, b) decimals.
  int twos = 0, fives = 0;
  while (den % FT::Denominator_type(2) == FT::Denominator_type(0)) {
    den /= FT::Denominator_type(2);
    ++twos;
  }
  while (den % FT::Denominator_type(5) == FT::Denominator_type(0)) {
    den /= FT::Denominator_type(5);
    ++fives;
  }
  if (den != FT::Denominator_type(1)) return detail::rational_text(q);
  std::string text = exact_to_decimal(value, std::max(twos, fives));  // exact: no rounding left
  if (text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  return text;
}

// ---- writing

std::string to_drn(const IntervalModel& m, const std::vector<bool>& goal, ModelState initial,
                   std::uint32_t horizon, Quantifier quantifier, const std::string& origin) {
  const bool imdp = m.type() == ModelType::Imdp;
  const ModelState init = initial.valid() ? initial : ModelState(0);
  std::uint32_t deadlocks = 0;
  for (std::uint32_t s = 0; s < m.num_states(); ++s)
    deadlocks += m.choice_begin(ModelState(s)) == m.choice_end(ModelState(s)) ? 1 : 0;
  // Endpoint texts once per value-table entry (one exact conversion each).
  std::vector<std::string> text(m.values().size());
  auto endpoint = [&](std::uint32_t id) -> const std::string& {
    if (text[id].empty()) text[id] = exact_decimal_or_fraction(m.value(id));
    return text[id];
  };
  std::ostringstream out;
  out << "// Interval " << (imdp ? "MDP" : "DTMC") << " exported by twtlkit from " << origin << "\n"
      << "// " << m.num_states() << " states, " << m.num_choices() << " choices, " << m.num_transitions()
      << " transitions; interval endpoints are exact (finite decimals, else p/q).\n";
  if (deadlocks > 0)
    out << "// " << deadlocks << " state(s) without a choice got the self-loop [1, 1] (same step-bounded "
        << "reachability).\n";
  out << "// Property: P" << to_string(quantifier) << "=? [ F<=" << horizon << " \"goal\" ]\n"
      << "@type: " << (imdp ? "MDP" : "DTMC") << "\n@parameters\n\n@reward_models\n\n@nr_states\n"
      << m.num_states() << "\n@nr_choices\n" << m.num_choices() + deadlocks << "\n@model\n";
  for (std::uint32_t s = 0; s < m.num_states(); ++s) {
    const ModelState st(s);
    out << "// " << m.state_name(st) << "\nstate " << s << (st == init ? " init" : "")
        << (goal[s] ? " goal" : "") << "\n";
    if (m.choice_begin(st) == m.choice_end(st)) {
      out << "\taction 0\n\t\t" << s << " : [1, 1]\n";
      continue;
    }
    for (std::uint32_t c = m.choice_begin(st); c < m.choice_end(st); ++c) {
      // An MDP keeps its labels (a word: blanks would split it); a DTMC's one choice is "0".
      std::string action = imdp ? m.action_name(c) : "0";
      for (char& ch : action)
        if (ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n' || ch == '[') ch = '_';
      if (action.empty()) action = "a" + std::to_string(m.action_id(c));
      out << "\taction " << action << "\n";
      for (std::uint32_t t = m.row_begin(c); t < m.row_end(c); ++t)
        out << "\t\t" << m.target(t).value() << " : [" << endpoint(m.lower_ids()[t]) << ", "
            << endpoint(m.upper_ids()[t]) << "]\n";
    }
  }
  return out.str();
}

// ---- reading

namespace {

class DrnReader {
 public:
  DrnReader(std::string_view text, const std::string& file, const DrnOptions& options)
      : text_(text), file_(file), options_(options) {}

  ModelReadResult read();

 private:
  struct Token {
    std::string_view text;
    std::size_t column = 0;  // 0-based
  };

  /// The next line that is not a comment (blank lines included); false at the end.
  bool next_line() {
    while (pos_ < text_.size()) {
      // A plain loop: lines are ~20 bytes, shorter than what memchr's set-up pays off for.
      std::size_t end = pos_;
      while (end < text_.size() && text_[end] != '\n') ++end;
      line_ = text_.substr(pos_, end - pos_);
      if (!line_.empty() && line_.back() == '\r') line_.remove_suffix(1);
      pos_ = end == text_.size() ? end : end + 1;
      ++line_number_;
      const std::size_t first = indent();
      if (first + 1 < line_.size() && line_[first] == '/' && line_[first + 1] == '/') continue;  // comment
      return true;
    }
    return false;
  }
  /// The tokens of the current line, in a buffer reused from line to line (a vector per line
  /// was most of reading a large file: one allocation per transition).
  const std::vector<Token>& tokens() {
    tokens_.clear();
    std::size_t i = 0;
    while (i < line_.size()) {
      while (i < line_.size() && (line_[i] == ' ' || line_[i] == '\t')) ++i;
      if (i >= line_.size()) break;
      const std::size_t b = i;
      if (line_[i] == '[') {  // a bracket group is one token: [lo, hi] or a reward vector
        const auto close = line_.find(']', i);
        i = close == std::string_view::npos ? line_.size() : close + 1;
      } else {
        while (i < line_.size() && line_[i] != ' ' && line_[i] != '\t') ++i;
      }
      tokens_.push_back({line_.substr(b, i - b), b});
    }
    return tokens_;
  }
  /// The number of blanks (spaces, tabs) that open the current line.
  [[nodiscard]] std::size_t indent() const {
    std::size_t i = 0;
    while (i < line_.size() && (line_[i] == ' ' || line_[i] == '\t')) ++i;
    return i;
  }
  bool blank() const { return indent() == line_.size(); }

  void error(std::size_t column, std::string message, std::string expected = {}) {
    logic::Diagnostic d;
    d.where = {file_, line_number_, static_cast<std::uint32_t>(column + 1)};
    d.message = std::move(message);
    d.expected = std::move(expected);
    d.source_line = std::string(line_);
    result_.diagnostics.push_back(std::move(d));
  }
  std::optional<std::uint64_t> count(std::string_view t) const {
    std::uint64_t v = 0;
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || p != t.data() + t.size()) return std::nullopt;
    return v;
  }
  /// The number on the line after a section header such as @nr_states.
  std::optional<std::uint64_t> section_count(const char* section) {
    if (!next_line()) {
      error(line_.size(), std::string("the file ends after ") + section, "a number");
      return std::nullopt;
    }
    const auto t = tokens();
    const auto v = t.size() == 1 ? count(t[0].text) : std::nullopt;
    if (!v) error(0, std::string("expected the number for ") + section, "a non-negative integer");
    return v;
  }
  std::optional<std::uint32_t> value(const Token& t, std::string_view number) {
    if (const auto known = values_.find(number)) return known;
    std::string why;
    const auto id = builder_->value_text(number, &why);
    if (!id) error(t.column, "bad probability '" + std::string(number) + "': " + why, "a number, decimal or p/q");
    else values_.insert(number, *id);
    return id;
  }

  bool read_header();
  void read_model();

  std::string_view text_;
  const std::string& file_;
  const DrnOptions& options_;
  std::size_t pos_ = 0;
  std::string_view line_;
  std::uint32_t line_number_ = 0;
  ModelReadResult result_;
  std::optional<IntervalModelBuilder> builder_;
  ModelType type_ = ModelType::Idtmc;
  std::uint64_t num_states_ = 0;
  std::optional<std::uint64_t> num_choices_;
  std::vector<std::uint32_t> entry_line_;  ///< the line of every add_transition, in order
  std::vector<Token> tokens_;              ///< tokens() of the current line
  detail::TextIndex values_;               ///< number text → value id, views into text_
};

bool DrnReader::read_header() {
  bool have_states = false;
  while (next_line()) {
    if (blank()) continue;
    const std::vector<Token> t = tokens();  // a copy: section_count() reads the next line
    const std::string_view head = t[0].text;
    if (!builder_) {
      if (head != "@type:") {
        error(t[0].column, "a DRN file starts with its @type section", "@type: DTMC or @type: MDP");
        return false;
      }
      if (t.size() != 2 || (t[1].text != "DTMC" && t[1].text != "MDP")) {
        error(t.size() > 1 ? t[1].column : line_.size(),
              "unsupported model type (twtlkit reads interval DTMCs and MDPs)", "DTMC or MDP");
        return false;
      }
      type_ = t[1].text == "MDP" ? ModelType::Imdp : ModelType::Idtmc;
      builder_.emplace(type_);
      continue;
    }
    if (head == "@parameters") {
      if (next_line() && !blank()) {
        error(0, "parametric models are not supported (the line after @parameters must be empty)");
        return false;
      }
    } else if (head == "@reward_models") {
      (void)next_line();  // the names; rewards do not enter reachability
    } else if (head == "@nr_states") {
      const auto n = section_count("@nr_states");
      if (!n) return false;
      if (*n == 0 || *n > 50'000'000) {
        error(0, "the number of states must be between 1 and 50,000,000");
        return false;
      }
      num_states_ = *n;
      have_states = true;
    } else if (head == "@nr_choices") {
      num_choices_ = section_count("@nr_choices");
      if (!num_choices_) return false;
    } else if (head == "@model") {
      if (!have_states) {
        error(t[0].column, "@model before @nr_states", "@nr_states, then its number, then @model");
        return false;
      }
      return true;
    } else {
      error(t[0].column, "unsupported section '" + std::string(head) + "'",
            "@parameters (empty), @reward_models, @nr_states, @nr_choices or @model");
      return false;
    }
  }
  error(line_.size(), "the file ends before its @model section");
  return false;
}

void DrnReader::read_model() {
  IntervalModelBuilder& b = *builder_;
  b.reserve(num_states_, text_.size() / 16);  // a transition line takes at least ~16 bytes
  entry_line_.reserve(text_.size() / 16);
  for (std::uint64_t s = 0; s < num_states_; ++s) b.add_state(std::to_string(s));
  ModelFile out;
  out.initial = ModelState::invalid();
  out.goal.assign(num_states_, false);
  bool any_goal = false;
  std::int64_t state = -1;           // the current state
  std::uint32_t action = 0;  // the current choice of it (valid when have_action)
  bool have_action = false;
  std::uint64_t choices = 0;
  std::uint32_t init_line = 0;
  bool dtmc_action_seen = false;
  while (next_line()) {
    if (blank()) continue;
    const auto& t = tokens();
    if (t[0].text == "state") {
      const auto id = t.size() > 1 ? count(t[1].text) : std::nullopt;
      if (!id || *id != static_cast<std::uint64_t>(state + 1)) {
        error(t.size() > 1 ? t[1].column : line_.size(),
              "states must be listed in order 0, 1, …; expected state " + std::to_string(state + 1));
        return;
      }
      if (*id >= num_states_) {
        error(t[1].column, "state " + std::to_string(*id) + " but @nr_states is " + std::to_string(num_states_));
        return;
      }
      state = static_cast<std::int64_t>(*id);
      have_action = false;
      dtmc_action_seen = false;
      for (std::size_t k = 2; k < t.size(); ++k) {
        const std::string_view label = t[k].text;
        if (label.front() == '[') continue;  // a state reward vector
        if (label.front() == '{' || label.front() == '!') {
          error(t[k].column, "observations and exit rates are not supported (interval DTMCs and MDPs only)");
          return;
        }
        if (label == "init") {
          if (out.initial.valid()) {
            error(t[k].column, "a second initial state (the first is on line " + std::to_string(init_line) +
                                   "); twtlkit answers the question for one initial state");
            return;
          }
          out.initial = ModelState(static_cast<std::uint32_t>(state));
          init_line = line_number_;
        }
        if (label == options_.goal_label) {
          out.goal[static_cast<std::size_t>(state)] = true;
          any_goal = true;
        }
      }
      continue;
    }
    if (state < 0) {
      error(t[0].column, "expected 'state 0' after @model", "state ID [labels]");
      return;
    }
    if (t[0].text == "action") {
      if (t.size() < 2 || t[1].text.front() == '[') {
        error(line_.size(), "an action needs a name or number", "action NAME");
        return;
      }
      if (type_ == ModelType::Idtmc && dtmc_action_seen) {
        error(t[0].column, "a DTMC state has exactly one action (use @type: MDP for several)");
        return;
      }
      dtmc_action_seen = true;
      action = b.action(type_ == ModelType::Imdp ? t[1].text : "");
      have_action = true;
      ++choices;
      continue;
    }
    // TARGET : VALUE
    if (!have_action) {
      error(t[0].column, "a transition before the state's first action", "action NAME");
      return;
    }
    const auto target = count(t[0].text);
    if (!target || t.size() < 3 || t[1].text != ":") {
      error(t[0].column, "expected a transition 'TARGET : [LO, HI]'", "TARGET : [LO, HI] or TARGET : P");
      return;
    }
    if (*target >= num_states_) {
      error(t[0].column, "successor " + std::to_string(*target) + " is not a state (@nr_states is " +
                             std::to_string(num_states_) + ")");
      return;
    }
    if (t.size() > 3) {
      error(t[3].column, "unexpected text after the probability");
      return;
    }
    std::string_view v = t[2].text;
    std::optional<std::uint32_t> lo, hi;
    if (v.front() == '[') {
      const auto comma = v.find(',');
      if (v.back() != ']' || comma == std::string_view::npos) {
        error(t[2].column, "an interval is written [LO, HI]", "[LO, HI]");
        return;
      }
      auto trim = [](std::string_view x) {
        while (!x.empty() && (x.front() == ' ' || x.front() == '\t')) x.remove_prefix(1);
        while (!x.empty() && (x.back() == ' ' || x.back() == '\t')) x.remove_suffix(1);
        return x;
      };
      lo = value(t[2], trim(v.substr(1, comma - 1)));
      hi = value(t[2], trim(v.substr(comma + 1, v.size() - comma - 2)));
    } else {
      lo = hi = value(t[2], v);
    }
    if (!lo || !hi) return;
    b.add_transition(ModelState(static_cast<std::uint32_t>(state)), action,
                     ModelState(static_cast<std::uint32_t>(*target)), *lo, *hi);
    entry_line_.push_back(line_number_);
  }
  if (static_cast<std::uint64_t>(state + 1) != num_states_) {
    error(line_.size(), "the file lists " + std::to_string(state + 1) + " states, @nr_states says " +
                            std::to_string(num_states_));
    return;
  }
  if (num_choices_ && *num_choices_ != choices) {
    error(0, "the file has " + std::to_string(choices) + " actions, @nr_choices says " +
                 std::to_string(*num_choices_));
    return;
  }
  if (!out.initial.valid()) {
    error(0, "no state has the label 'init'", "state ID init");
    return;
  }
  if (!any_goal) {
    error(0, "no state has the goal label '" + options_.goal_label + "'",
          "state ID " + options_.goal_label + " (or choose the label with --goal-label)");
    return;
  }
  BuildResult built = b.build();
  for (const auto& p : built.problems) {
    logic::Diagnostic d;
    const std::uint32_t line = p.entry < entry_line_.size() ? entry_line_[p.entry] : 0;
    d.where = {file_, line, line ? 1u : 0u};
    d.message = (p.state.valid() ? "state " + std::to_string(p.state.value()) +
                                       (type_ == ModelType::Imdp ? ", action '" + p.action + "'" : "") + ": "
                                 : "") +
                p.message;
    d.source_line = line ? logic::line_of(text_, line) : "";
    result_.diagnostics.push_back(std::move(d));
  }
  if (!built.model) return;
  out.model = std::move(*built.model);
  result_.file = std::move(out);
}

ModelReadResult DrnReader::read() {
  if (read_header()) read_model();
  if (!result_.diagnostics.empty()) result_.file.reset();
  return std::move(result_);
}

}  // namespace

ModelReadResult read_model_drn(std::string_view text, const std::string& file_name,
                               const DrnOptions& options) {
  return DrnReader(text, file_name, options).read();
}

}  // namespace twtlkit::verify
