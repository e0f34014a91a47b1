#include "twtlkit/logic/trace.hpp"

#include <string>

namespace twtlkit::logic {

namespace {
bool is_separator(char c) {
  return c == ' ' || c == '\t' || c == ',' || c == '\r' || c == '\f' || c == '\v';
}
bool is_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}
std::string known_list(const std::vector<std::string>& props) {
  if (props.empty()) return "none";
  std::string out;
  for (const auto& p : props) {
    if (!out.empty()) out += ", ";
    out += p;
  }
  return out;
}
}  // namespace

TraceResult parse_trace(std::string_view text, std::string_view file_name,
                        const std::vector<std::string>& props) {
  TraceResult result;
  std::size_t errors = 0;
  SourceLocation first_unlisted;
  std::size_t begin = 0;
  std::uint32_t line = 0;
  while (begin < text.size()) {
    ++line;
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view content = text.substr(begin, end - begin);
    begin = end + 1;
    const auto first = content.find_first_not_of(" \t\r\f\v");
    if (first != std::string_view::npos && content[first] == '#') continue;  // comment line
    const std::string_view step = content.substr(0, content.find('#'));
    Letter letter = 0;
    std::size_t i = 0;
    while (i < step.size()) {
      if (is_separator(step[i])) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < step.size() && !is_separator(step[j])) ++j;
      const std::string_view name = step.substr(i, j - i);
      bool valid = !(name[0] >= '0' && name[0] <= '9');
      for (char c : name) valid = valid && is_name_char(c);
      const auto bit = proposition_bit(props, name);
      if (valid && bit && *bit < 32) {
        letter |= Letter{1} << *bit;
        i = j;
        continue;
      }
      // A diagnostic holds a copy of its line, so list only the first kMaxTraceErrors: a long
      // line of bad names would otherwise cost (names × line length) time and memory.
      if (++errors > kMaxTraceErrors) {
        if (errors == kMaxTraceErrors + 1) first_unlisted = {std::string(file_name), line,
                                                             static_cast<std::uint32_t>(i + 1)};
        i = j;
        continue;
      }
      Diagnostic d;
      d.where = {std::string(file_name), line, static_cast<std::uint32_t>(i + 1)};
      d.source_line =
          std::string(content.substr(0, content.size() - (content.ends_with('\r') ? 1 : 0)));
      d.length = static_cast<std::uint32_t>(name.size());
      if (!valid) {
        d.message = "'" + std::string(name) + "' is not a proposition name";
        d.expected = "names separated by blanks or commas";
      } else {
        d.message = "unknown proposition '" + std::string(name) + "'";
        d.expected = "one of the formula's propositions: " + known_list(props);
      }
      result.diagnostics.push_back(std::move(d));
      i = j;
    }
    result.word.push_back(letter);
  }
  if (errors > kMaxTraceErrors) {
    Diagnostic d;
    d.where = std::move(first_unlisted);
    d.message = std::to_string(errors - kMaxTraceErrors) +
                " more unknown or malformed proposition names from here on (only the first " +
                std::to_string(kMaxTraceErrors) + " are listed)";
    result.diagnostics.push_back(std::move(d));
  }
  return result;
}

}  // namespace twtlkit::logic
