#include "io.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

namespace twtlkit::cli {

std::optional<std::string> read_text(const std::string& path, std::string& error) {
  if (path == "-") {
    // Standard input can be read once; a second '-' (e.g. `monitor - --trace -`) would silently
    // read nothing, so it is a usage error instead.
    static std::atomic<bool> stdin_taken{false};
    if (stdin_taken.exchange(true)) {
      error = "standard input ('-') can be read only once per command";
      return std::nullopt;
    }
    std::ostringstream buffer;
    buffer << std::cin.rdbuf();
    return buffer.str();
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    error = path + ": is a directory";
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open for reading";
    return std::nullopt;
  }
  // One read of the file's size (a 48 MB model read byte by byte through istreambuf_iterator
  // took most of `verify`'s reading time), then whatever follows if the file grew meanwhile.
  std::string content;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > 0) {
    content.resize(static_cast<std::size_t>(size));
    in.read(content.data(), static_cast<std::streamsize>(size));
    content.resize(static_cast<std::size_t>(in.gcount()));
  }
  if (!in.bad() && in.good()) content.append(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) {
    error = path + ": read error";
    return std::nullopt;
  }
  return content;
}

InputText::InputText(InputText&& other) noexcept { *this = std::move(other); }

InputText& InputText::operator=(InputText&& other) noexcept {
  if (this == &other) return *this;
  if (map_ != nullptr) munmap(map_, map_size_);
  owned_ = std::move(other.owned_);
  map_ = other.map_;
  map_size_ = other.map_size_;
  view_ = map_ != nullptr ? std::string_view(static_cast<const char*>(map_), map_size_) : std::string_view(owned_);
  other.map_ = nullptr;
  other.map_size_ = 0;
  other.view_ = {};
  return *this;
}

InputText::~InputText() {
  if (map_ != nullptr) munmap(map_, map_size_);
}

std::optional<InputText> read_input(const std::string& path, std::string& error) {
  InputText out;
  if (path != "-") {
    const int fd = open(path.c_str(), O_RDONLY);
    struct stat st {};
    if (fd >= 0 && fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
      void* p = mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      close(fd);
      if (p != MAP_FAILED) {
        out.map_ = p;
        out.map_size_ = static_cast<std::size_t>(st.st_size);
        out.view_ = std::string_view(static_cast<const char*>(p), out.map_size_);
        return out;
      }
    } else if (fd >= 0) {
      close(fd);
    }
  }
  auto text = read_text(path, error);  // stdin, empty or special files, or mmap refused
  if (!text) return std::nullopt;
  out.owned_ = std::move(*text);
  out.view_ = out.owned_;
  return out;
}

bool check_writable(const std::string& path, bool overwrite, std::string& error) {
  if (path == "-") return true;
  if (path.empty()) {
    error = "an output file name is empty";
    return false;
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    error = path + ": is a directory";
    return false;
  }
  // The same test as write_text's, so the early answer is the late one.
  if (!overwrite && std::filesystem::exists(path, ec)) {
    error = path + ": exists; pass --force to replace it";
    return false;
  }
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
    error = path + ": cannot open for writing (no directory " + parent.string() + ")";
    return false;
  }
  return true;
}

bool write_text(const std::string& path, const std::string& content, bool overwrite,
                std::string& error) {
  if (path == "-") {
    std::cout << content;
    std::cout.flush();
    return static_cast<bool>(std::cout);
  }
  std::error_code ec;
  if (!overwrite && std::filesystem::exists(path, ec)) {
    error = path + ": exists; pass --force to replace it";
    return false;
  }
  // A symlink, device or FIFO the user named (e.g. /dev/null) is written through, never replaced.
  const auto status = std::filesystem::symlink_status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << content;
    out.flush();
    if (!out) {
      error = path + ": write error";
      return false;
    }
    return true;
  }
  // Write to a sibling temporary and rename, so a failed write never leaves half a file.
  const std::string temporary = path + ".tmp-twtlkit";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      error = path + ": cannot open for writing";
      return false;
    }
    out << content;
    out.flush();
    if (!out) {
      error = path + ": write error";
      std::filesystem::remove(temporary, ec);
      return false;
    }
  }
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    error = path + ": " + ec.message();
    std::filesystem::remove(temporary, ec);
    return false;
  }
  return true;
}

bool write_durable(const std::string& path, const std::string& content, std::string& error) {
  // temporary file, write, fsync, rename over the old one, fsync the directory: after a crash at
  // any point the path holds the old content or the new one, never a mix (POSIX rename is atomic).
  const std::filesystem::path target(path);
  const std::string temporary = path + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    error = temporary + ": cannot open for writing: " + std::strerror(errno);
    return false;
  }
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = temporary + ": write error: " + std::strerror(errno);
      ::close(fd);
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    error = temporary + ": fsync/close: " + std::strerror(errno);
    return false;
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    error = path + ": rename: " + std::strerror(errno);
    return false;
  }
  const std::string dir = target.has_parent_path() ? target.parent_path().string() : ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0 || ::fsync(dfd) != 0) {
    error = dir + ": fsync of the directory: " + std::strerror(errno);
    if (dfd >= 0) ::close(dfd);
    return false;
  }
  ::close(dfd);
  return true;
}

std::optional<mdp::Cell> parse_cell(std::string text) {
  for (char& c : text)
    if (c == '(' || c == ')' || c == ',') c = ' ';
  std::istringstream in(text);
  mdp::Cell cell;
  if (!(in >> cell.row >> cell.col)) return std::nullopt;
  std::string rest;
  if (in >> rest) return std::nullopt;
  return cell;
}

namespace {
// A string value no other output contains: nlohmann escapes the control character as \u001f.
constexpr std::string_view kNumberMark = "\x1fnumber:";
constexpr std::string_view kDumpedMark = "\"\\u001fnumber:";
}  // namespace

nlohmann::ordered_json json_number_text(const std::string& text) { return std::string(kNumberMark) + text; }

std::string dump_json(const nlohmann::ordered_json& j, int indent) {
  const std::string dumped = j.dump(indent);
  std::string out;
  out.reserve(dumped.size());
  std::size_t from = 0;
  for (std::size_t at; (at = dumped.find(kDumpedMark, from)) != std::string::npos;) {
    const std::size_t begin = at + kDumpedMark.size();
    const std::size_t end = dumped.find('"', begin);  // a number text holds no quote
    out.append(dumped, from, at - from).append(dumped, begin, end - begin);
    from = end + 1;
  }
  return out.append(dumped, from, std::string::npos);
}

}  // namespace twtlkit::cli
