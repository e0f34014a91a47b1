// A robot's checkpoint as sealed text (checkpoint.hpp).
#include "twtlkit/fleet/checkpoint.hpp"

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "twtlkit/verify/sha256.hpp"

namespace twtlkit::fleet {

namespace {

constexpr const char* kMagic = "twtlkit-robot-checkpoint 1";

std::string hex_double(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", x);
  return buffer;
}

template <typename T>
void write_row(std::string& out, const char* key, std::size_t k, const std::vector<T>& row) {
  out += key;
  out += ' ' + std::to_string(k) + ' ' + std::to_string(row.size());
  for (const T& x : row) {
    out += ' ';
    if constexpr (std::is_same_v<T, double>)
      out += hex_double(x);
    else
      out += std::to_string(x);
  }
  out += '\n';
}

/// Reads "key [k] size v…" lines; throws std::runtime_error with the line's number.
class Reader {
 public:
  explicit Reader(std::string_view body) : in_(std::string(body)) {}

  std::istringstream line(const char* key) {
    std::string text;
    ++number_;
    if (!std::getline(in_, text)) fail(std::string("missing line '") + key + "'");
    std::istringstream words(text);
    std::string got;
    words >> got;
    if (got != key) fail("expected '" + std::string(key) + "', found '" + got + "'");
    return words;
  }

  template <typename T>
  std::vector<T> row(const char* key, std::size_t k) {
    std::istringstream w = line(key);
    std::size_t index = 0, size = 0;
    if (!(w >> index >> size) || index != k)
      fail(std::string(key) + ": expected task " + std::to_string(k));
    if (size > (1u << 26)) fail(std::string(key) + ": implausible size " + std::to_string(size));
    std::vector<T> out(size);
    for (T& x : out) {
      std::string word;
      if (!(w >> word)) fail(std::string(key) + ": " + std::to_string(size) + " numbers expected");
      x = number<T>(word, key);
    }
    std::string extra;
    if (w >> extra) fail(std::string(key) + ": more than " + std::to_string(size) + " numbers");
    return out;
  }

  template <typename T>
  T number(const std::string& word, const char* key) {
    char* end = nullptr;
    T x{};
    if constexpr (std::is_same_v<T, double>)
      x = std::strtod(word.c_str(), &end);
    else
      x = static_cast<T>(std::strtoull(word.c_str(), &end, 10));
    if (end == word.c_str() || *end != '\0')
      fail(std::string(key) + ": '" + word + "' is not a number");
    return x;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("line " + std::to_string(number_) + ": " + what);
  }

 private:
  std::istringstream in_;
  std::size_t number_ = 0;
};

}  // namespace

std::string encode_checkpoint(const RobotCheckpoint& c) {
  std::string out = std::string(kMagic) + "\n";
  out += "robot " + c.robot_id + "\n";
  out += "index " + std::to_string(c.robot_index) + "\n";
  out += "scenario " + c.scenario_sha256 + "\n";
  out += "run " + c.run_id + "\n";
  out += "episodes " + std::to_string(c.episodes_done) + "\n";
  out += "state " + std::to_string(c.learned.state.value()) + "\n";
  out += "tasks " + std::to_string(c.learned.values.size()) + "\n";
  for (std::size_t k = 0; k < c.learned.values.size(); ++k) {
    write_row(out, "values", k, c.learned.values[k]);
    write_row(out, "n", k, c.learned.n.at(k));
    write_row(out, "n_success", k, c.learned.n_success.at(k));
  }
  write_row(out, "q", 0, c.learned.q);
  out += "stream " + c.stream + "\n";
  return out + "sha256 " + verify::sha256_hex(out) + "\n";
}

CheckpointRead decode_checkpoint(std::string_view text, std::string_view robot_id,
                                 std::string_view scenario_sha256) {
  CheckpointRead r;
  // The seal first: nothing of an altered or truncated file is read.
  const std::size_t seal = text.rfind("sha256 ");
  if (text.substr(0, std::string_view(kMagic).size()) != kMagic) {
    r.error = "not a twtlkit robot checkpoint (no '" + std::string(kMagic) + "' header)";
    return r;
  }
  if (seal == std::string_view::npos || (seal > 0 && text[seal - 1] != '\n')) {
    r.error = "no checksum line: the file is cut short";
    return r;
  }
  std::string_view digest = text.substr(seal + 7);
  while (!digest.empty() && (digest.back() == '\n' || digest.back() == '\r'))
    digest.remove_suffix(1);
  const std::string_view body = text.substr(0, seal);
  if (verify::sha256_hex(body) != digest) {
    r.error = "checksum mismatch: the file was altered or is incomplete";
    return r;
  }
  try {
    Reader in(body);
    RobotCheckpoint c;
    (void)in.line("twtlkit-robot-checkpoint");
    auto word = [&](const char* key) {
      std::istringstream w = in.line(key);
      std::string v;
      w >> v;
      return v;
    };
    c.robot_id = word("robot");
    c.robot_index = static_cast<std::uint32_t>(in.number<std::uint64_t>(word("index"), "index"));
    c.scenario_sha256 = word("scenario");
    c.run_id = word("run");
    c.episodes_done = in.number<std::uint64_t>(word("episodes"), "episodes");
    c.learned.state =
        mdp::MdpState(static_cast<std::uint32_t>(in.number<std::uint64_t>(word("state"), "state")));
    const std::size_t tasks = in.number<std::uint64_t>(word("tasks"), "tasks");
    if (tasks > 4096) in.fail("implausible task count " + std::to_string(tasks));
    for (std::size_t k = 0; k < tasks; ++k) {
      c.learned.values.push_back(in.row<double>("values", k));
      c.learned.n.push_back(in.row<std::uint64_t>("n", k));
      c.learned.n_success.push_back(in.row<std::uint64_t>("n_success", k));
    }
    c.learned.q = in.row<double>("q", 0);
    std::istringstream stream = in.line("stream");
    std::getline(stream >> std::ws, c.stream);
    mdp::Rng check;
    std::istringstream state(c.stream);
    if (!(state >> check)) in.fail("stream: not a random stream state");
    if (c.robot_id != robot_id) {
      r.error = "foreign checkpoint: it is robot '" + c.robot_id + "'s, not '" +
                std::string(robot_id) + "'s";
      return r;
    }
    if (c.scenario_sha256 != scenario_sha256) {
      r.error = "foreign checkpoint: written for the scenario with SHA-256 " + c.scenario_sha256 +
                ", this scenario has " + std::string(scenario_sha256);
      return r;
    }
    r.checkpoint = std::move(c);
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  return r;
}

}  // namespace twtlkit::fleet
