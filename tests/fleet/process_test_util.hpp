#pragma once
// Helpers of the fleet's multi-process tests: scratch directories, twtlkit child processes bounded
// by a watchdog that signals only their own PIDs (launch.hpp), waiting for a log line.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "launch.hpp"

namespace twtlkit::cli {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

inline const std::string kTwtlkit = TWTLKIT_EXECUTABLE;
inline const std::string kCase1 = std::string(TWTLKIT_SOURCE_DIR) + "/specs/paper-case1.yaml";
inline const std::string kSmall = std::string(TWTLKIT_FLEET_TEST_DATA) + "/small.yaml";

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fresh scratch directory for one test.
inline fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(TWTLKIT_BINARY_DIR) / "work-process" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// Starts twtlkit with `args`, stdout and stderr to `log`.
inline Child start(const std::string& name, std::vector<std::string> args, const fs::path& log) {
  Child c;
  c.name = name;
  c.log = log.string();
  args.insert(args.begin(), kTwtlkit);
  std::string error;
  if (!spawn(c, args, error)) throw std::runtime_error(error);
  return c;
}

/// Runs twtlkit to the end (bounded): its exit code, output in `log`.
inline int run(const std::vector<std::string>& args, const fs::path& log,
               std::chrono::seconds limit = 240s) {
  std::vector<Child> c{start("twtlkit", args, log)};
  supervise(c, Clock::now() + limit, 3s, 0, 0ms);
  return c[0].killed ? -1 : c[0].exit_code.value_or(-1);
}

/// Waits (bounded) until `file` contains `text`.
inline bool wait_for(const fs::path& file, const std::string& text,
                     std::chrono::seconds limit = 60s) {
  const auto deadline = Clock::now() + limit;
  while (Clock::now() < deadline) {
    if (slurp(file).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

inline std::vector<std::string> dds(const std::string& fleet, int domain) {
  return {"--fleet", fleet, "--domain", std::to_string(domain)};
}

template <typename... V>
std::vector<std::string> cat(std::vector<std::string> a, const V&... more) {
  (a.insert(a.end(), more.begin(), more.end()), ...);
  return a;
}

}  // namespace twtlkit::cli
