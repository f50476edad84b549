#include "strider/common/fileio.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>

namespace strider {

namespace fs = std::filesystem;

namespace {

std::string size_text(std::uint64_t bytes) {
  if (bytes % (std::uint64_t(1) << 30) == 0) return std::to_string(bytes >> 30) + " GiB";
  if (bytes % (std::uint64_t(1) << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

std::runtime_error too_large(std::uint64_t max_bytes) {
  return std::runtime_error("larger than the " + size_text(max_bytes) +
                            " limit for this kind of input");
}

// Temporary files being written, for the signal handler: fixed slots, so that the handler only
// reads memory that is never reallocated, and a lock-free flag per slot.
constexpr int kTempSlots = 32;
struct TempSlot {
  std::atomic<bool> live{false};
  char path[PATH_MAX];
};
TempSlot temp_slots[kTempSlots];
std::mutex temp_mutex;
constexpr std::array<int, 3> kCleanupSignals = {SIGINT, SIGTERM, SIGHUP};

extern "C" void remove_temps_and_reraise(int sig) {
  const int saved = errno;
  for (auto& slot : temp_slots)
    if (slot.live.load()) ::unlink(slot.path);
  errno = saved;
  // SA_RESETHAND restored the default action; SA_NODEFER lets it act now.
  ::raise(sig);
}

// Installs the handler for each cleanup signal whose action is the default (an ignored signal
// or a handler of the program's own is left alone). Checked on every write: SA_RESETHAND and
// fork() leave the default action behind.
void install_cleanup_handlers() {
  for (int sig : kCleanupSignals) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0 || (old.sa_flags & SA_SIGINFO) ||
        old.sa_handler != SIG_DFL)
      continue;
    struct sigaction sa {};
    sa.sa_handler = remove_temps_and_reraise;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND | SA_NODEFER;
    ::sigaction(sig, &sa, nullptr);
  }
}

// Blocks the cleanup signals for its lifetime, so a temporary file is never created unregistered.
class SignalBlock {
 public:
  SignalBlock() {
    sigset_t set;
    sigemptyset(&set);
    for (int sig : kCleanupSignals) sigaddset(&set, sig);
    ::pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~SignalBlock() { ::pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  SignalBlock(const SignalBlock&) = delete;
  SignalBlock& operator=(const SignalBlock&) = delete;

 private:
  sigset_t old_;
};

int register_temp(const std::string& path) {
  if (path.size() >= PATH_MAX) return -1;
  std::lock_guard<std::mutex> lock(temp_mutex);
  for (int i = 0; i < kTempSlots; ++i) {
    if (temp_slots[i].live.load()) continue;
    std::memcpy(temp_slots[i].path, path.c_str(), path.size() + 1);
    temp_slots[i].live.store(true);
    return i;
  }
  return -1;
}

void unregister_temp(int slot) {
  if (slot >= 0) temp_slots[slot].live.store(false);
}

// The temporary files of `filename` are named PREFIX + PID + "-XXXXXX", PREFIX ".NAME.tmp-". A
// name too long to take those 23 bytes more keeps its first bytes and a CRC-32 of the whole
// name, so that a legal name (up to NAME_MAX) never makes an illegal temporary name.
constexpr std::size_t kTempSuffixBytes = 10 + 1 + 6;  // the PID, '-', XXXXXX
std::string temp_prefix(const std::string& filename) {
  std::string name = filename;
  const std::size_t room = NAME_MAX - kTempSuffixBytes - 6;  // 6: '.' and ".tmp-"
  if (name.size() > room) {
    char crc[9];
    std::snprintf(crc, sizeof crc, "%08x", crc32(filename.data(), filename.size()));
    name.resize(room - 9);
    name.append(1, '~').append(crc);
  }
  // Built piecewise: GCC 12 warns falsely (-Wrestrict) on "." + std::string.
  std::string prefix(1, '.');
  prefix.append(name).append(".tmp-");
  return prefix;
}

// Whether an output path is written in place rather than through a temporary file: a symbolic
// link (to anything, /dev/stdout and /proc/self/fd/N included) or an existing file that is not a
// regular file (a device, a FIFO, a socket).
bool written_through(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return false;
  return S_ISLNK(st.st_mode) || !S_ISREG(st.st_mode);
}

// Writes all of `piece` to `fd`, retrying short writes and EINTR.
void write_all(int fd, std::string_view piece, const std::string& path) {
  std::size_t written = 0;
  while (written < piece.size()) {
    const ssize_t n = ::write(fd, piece.data() + written, piece.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
    }
    written += static_cast<std::size_t>(n);
  }
}

// Removes `.NAME.tmp-PID-XXXXXX` files of `filename` in `dir` whose writer no longer runs.
void remove_stale_temps(const fs::path& dir, const std::string& filename) {
  const std::string prefix = temp_prefix(filename);
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  while (const dirent* e = ::readdir(d)) {
    const std::string_view name(e->d_name);
    if (name.size() <= prefix.size() || name.substr(0, prefix.size()) != prefix) continue;
    const std::string_view rest = name.substr(prefix.size());
    const auto dash = rest.find('-');
    if (dash == 0 || dash == std::string_view::npos || rest.size() - dash - 1 != 6) continue;
    long long pid = 0;
    bool digits = true;
    for (char c : rest.substr(0, dash)) {
      if (c < '0' || c > '9' || pid > INT_MAX / 10) {
        digits = false;
        break;
      }
      pid = pid * 10 + (c - '0');
    }
    if (!digits || pid <= 0 || pid == ::getpid()) continue;
    if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to ask)
    ::unlink((dir / std::string(name)).c_str());
  }
  ::closedir(d);
}

// The committed outputs (committed_outputs()): path and whether it is a directory.
std::mutex committed_mutex;
std::vector<std::pair<std::string, bool>>& committed() {
  static std::vector<std::pair<std::string, bool>> list;
  return list;
}
void record_committed(const std::string& path, bool directory) {
  std::lock_guard<std::mutex> lock(committed_mutex);
  committed().emplace_back(path, directory);
}

}  // namespace

std::vector<std::string> committed_outputs() {
  std::lock_guard<std::mutex> lock(committed_mutex);
  std::vector<std::string> out;
  for (const auto& c : committed()) out.push_back(c.first);
  return out;
}

int remove_committed_outputs() noexcept {
  std::lock_guard<std::mutex> lock(committed_mutex);
  int removed = 0;
  auto& list = committed();
  for (auto it = list.rbegin(); it != list.rend(); ++it)
    removed += (it->second ? ::rmdir(it->first.c_str()) : ::unlink(it->first.c_str())) == 0;
  list.clear();
  return removed;
}

void keep_committed_outputs() {
  std::lock_guard<std::mutex> lock(committed_mutex);
  committed().clear();
}

void create_output_directory(const std::string& dir) {
  if (dir.empty()) throw std::runtime_error("an output directory is required (it is empty)");
  // The missing ancestors, outermost first, each created and recorded.
  std::vector<fs::path> missing;
  std::error_code ec;
  for (fs::path p = fs::path(dir).lexically_normal(); !p.empty() && !fs::exists(p, ec);
       p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (::mkdir(it->c_str(), 0777) != 0 && errno != EEXIST)
      throw std::runtime_error(dir + ": cannot create the directory: " + std::strerror(errno));
    record_committed(it->string(), true);
  }
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw std::runtime_error(dir + ": is not a directory");
}

std::string read_text_file(const std::string& path, std::uint64_t max_bytes,
                           const std::function<void(std::string_view head)>& check_head) {
  int fd = 0;
  if (path != "-") {
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw std::runtime_error("is a directory, not a file");
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw std::runtime_error(std::string("cannot open: ") + std::strerror(errno));
  }
  struct Closer {
    int fd;
    ~Closer() {
      if (fd > 0) ::close(fd);
    }
  } closer{fd};
  std::string text;
  bool head_checked = !check_head;
  auto read_error = [&] {
    return std::runtime_error(path == "-" ? std::string("cannot read standard input: ") +
                                                std::strerror(errno)
                                          : std::string("cannot read: ") + std::strerror(errno));
  };
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
    // A regular file: read straight into a buffer of its size, the head first.
    if (std::uint64_t(st.st_size) > max_bytes) throw too_large(max_bytes);
    text.resize(std::size_t(st.st_size));
    std::size_t done = 0;
    while (done < text.size()) {
      const std::size_t want =
          done < kHeadBytes ? std::min(kHeadBytes, text.size()) - done : text.size() - done;
      const ssize_t n = ::read(fd, text.data() + done, want);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw read_error();
      if (n == 0) break;  // the file shrank
      done += std::size_t(n);
      if (!head_checked && (done >= kHeadBytes || done == text.size())) {
        head_checked = true;
        check_head(std::string_view(text).substr(0, std::min(done, kHeadBytes)));
      }
    }
    text.resize(done);
    if (done < std::size_t(st.st_size)) return text;
    // Whatever the file grew by since fstat is read below.
    char more;
    ssize_t n;
    do n = ::read(fd, &more, 1);
    while (n < 0 && errno == EINTR);
    if (n < 0) throw read_error();
    if (n == 0) return text;
    text.push_back(more);
  }
  for (;;) {
    // The head first, in full, then the rest in pieces of 1 MiB.
    const std::size_t want = text.size() < kHeadBytes ? kHeadBytes - text.size() : 1 << 20;
    const std::size_t old = text.size();
    text.resize(old + want);
    const ssize_t n = ::read(fd, text.data() + old, want);
    if (n < 0) {
      text.resize(old);
      if (errno == EINTR) continue;
      throw read_error();
    }
    text.resize(old + std::size_t(n));
    if (!head_checked && (n == 0 || text.size() >= kHeadBytes)) {
      head_checked = true;
      check_head(std::string_view(text).substr(0, kHeadBytes));
    }
    if (n == 0) break;
    if (text.size() > max_bytes) throw too_large(max_bytes);
  }
  return text;
}

void write_file_atomic(const std::string& path, std::string_view bytes) {
  write_file_atomic(path, [&](const std::function<void(std::string_view)>& put) { put(bytes); });
}

void write_file_atomic(
    const std::string& path,
    const std::function<void(const std::function<void(std::string_view)>& put)>& produce) {
  if (path == "-") {
    produce([](std::string_view piece) {
      if (std::fwrite(piece.data(), 1, piece.size(), stdout) != piece.size())
        throw std::runtime_error(std::string("cannot write standard output: ") +
                                 std::strerror(errno));
    });
    if (std::fflush(stdout) != 0)
      throw std::runtime_error(std::string("cannot write standard output: ") +
                               std::strerror(errno));
    return;
  }
  if (path.empty()) throw std::runtime_error("an output path is required (it is empty)");
  const fs::path target(path);
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw std::runtime_error(path + ": is a directory");
  if (written_through(path)) {
    // Renaming over a link would replace the link (/dev/stdout for the whole machine), and over a
    // device or FIFO the device: open what it names and write there.
    const int out = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (out < 0) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
    try {
      produce([&](std::string_view piece) { write_all(out, piece, path); });
    } catch (...) {
      ::close(out);
      throw;
    }
    if (::close(out) != 0)
      throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
    return;
  }
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string filename = target.filename().string();
  remove_stale_temps(dir, filename);
  install_cleanup_handlers();
  std::string hidden = temp_prefix(filename);
  hidden.append(std::to_string(::getpid())).append("-XXXXXX");
  std::string tmpl = (dir / hidden).string();
  int fd = -1, slot = -1;
  {
    const SignalBlock block;
    fd = ::mkstemp(tmpl.data());
    if (fd >= 0) slot = register_temp(tmpl);
  }
  if (fd < 0)
    throw std::runtime_error(path + ": cannot create a temporary file: " + std::strerror(errno));
  auto discard = [&] {
    ::close(fd);
    ::unlink(tmpl.c_str());
    unregister_temp(slot);
  };
  try {
    produce([&](std::string_view piece) { write_all(fd, piece, path); });
  } catch (...) {
    discard();
    throw;
  }
  // mkstemp creates 0600; give the file the usual permissions of a new file.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  if (::close(fd) != 0 || std::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmpl.c_str());
    unregister_temp(slot);
    throw std::runtime_error(path + ": cannot write: " + why);
  }
  unregister_temp(slot);
  record_committed(path, false);
}

void check_json_depth(std::string_view text) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        throw std::runtime_error("nested deeper than " + std::to_string(kMaxJsonDepth) +
                                 " levels (at byte " + std::to_string(i + 1) + ")");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

std::string json_excerpt(const nlohmann::json& value, std::size_t max_chars) {
  std::string text = json_text(value);
  if (text.size() <= max_chars) return text;
  std::size_t keep = max_chars > 3 ? max_chars - 3 : 0;
  while (keep > 0 && (static_cast<unsigned char>(text[keep]) & 0xC0) == 0x80) --keep;
  text.resize(keep);
  return text + "...";
}

nlohmann::json read_json_object(const std::string& path, const std::string& what) {
  nlohmann::json j;
  try {
    j = parse_json(read_text_file(path, kMaxJsonBytes));
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read " + what + ": " + e.what());
  }
  if (!j.is_object()) throw std::runtime_error(path + ": " + what + " must be a JSON object");
  return j;
}

FileKind sniff_file_kind(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return FileKind::empty;
  char buf[64];
  ssize_t n;
  do n = ::read(fd, buf, sizeof buf);
  while (n < 0 && errno == EINTR);
  ::close(fd);
  if (n <= 0) return FileKind::empty;
  const std::string_view all(buf, std::size_t(n));
  if (all.substr(0, 8) == "STRIDRCL") return FileKind::clip_set;
  if (all.substr(0, 8) == "STRIDRNN") return FileKind::checkpoint;
  if (all.substr(0, 4) == "\x89PNG") return FileKind::png;
  if (all.substr(0, 6) == "GIF87a" || all.substr(0, 6) == "GIF89a") return FileKind::gif;
  if (all.substr(0, 4) == "RIFF" && all.substr(8, 4) == "WEBP") return FileKind::webp;
  std::string_view s = all;
  if (s.substr(0, 3) == "\xEF\xBB\xBF") s.remove_prefix(3);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  auto starts_nocase = [&](std::string_view word) {
    if (s.size() < word.size()) return false;
    for (std::size_t i = 0; i < word.size(); ++i)
      if (std::toupper(static_cast<unsigned char>(s[i])) != word[i]) return false;
    return true;
  };
  if (starts_nocase("HIERARCHY")) return FileKind::bvh;
  if (starts_nocase("<?XML") || starts_nocase("<SVG")) return FileKind::svg;
  if (!s.empty() && (s.front() == '{' || s.front() == '[')) return FileKind::json;
  if (starts_nocase("EPOCH,")) return FileKind::csv;
  return s.empty() ? FileKind::empty : FileKind::other;
}

const char* describe(FileKind kind) {
  switch (kind) {
    case FileKind::empty:
      return "an empty file";
    case FileKind::bvh:
      return "a BVH file";
    case FileKind::clip_set:
      return "a clip set";
    case FileKind::checkpoint:
      return "a model or checkpoint";
    case FileKind::png:
      return "a PNG picture";
    case FileKind::svg:
      return "an SVG picture";
    case FileKind::gif:
      return "a GIF animation";
    case FileKind::webp:
      return "a WebP animation";
    case FileKind::json:
      return "a JSON file";
    case FileKind::csv:
      return "a loss CSV";
    case FileKind::other:
      break;
  }
  return "a file of another kind";
}

namespace {

// Refuses an output whose last component is longer than its directory's file system allows, so
// that a run fails before its work rather than when it writes.
void check_name_length(const std::string& output) {
  const fs::path p(output);
  const std::string name = p.filename().string();
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  long max = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  if (max <= 0) max = NAME_MAX;
  if (name.size() > std::size_t(max))
    throw std::runtime_error(output + ": cannot write: the file name is " +
                             std::to_string(name.size()) + " bytes, more than the " +
                             std::to_string(max) + " its file system allows");
}

// Whether two paths name one file: the same path, or (both existing) the same device and inode.
bool same_file(const std::string& a, const std::string& b) {
  if (a.empty() || a == "-" || b.empty() || b == "-") return false;
  if (fs::path(a).lexically_normal() == fs::path(b).lexically_normal()) return true;
  struct stat sa = {}, sb = {};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

}  // namespace

void check_output_path(const std::string& output, const std::vector<std::string>& inputs,
                       FileKind expected, bool force) {
  if (output == "-") return;
  if (output.empty()) throw UsageError("an output path is required (it is empty)");
  struct stat out {};
  const bool exists = ::stat(output.c_str(), &out) == 0;
  if (exists && S_ISDIR(out.st_mode)) throw UsageError(output + ": is a directory, not a file");
  for (const auto& input : inputs)
    if (same_file(input, output))
      throw UsageError(output + ": is also an input of this run (" + input +
                       "); writing it would destroy the input: choose another output");
  if (exists && !S_ISREG(out.st_mode)) return;  // a device or FIFO: written in place
  const bool through = written_through(output);
  if (through) {
    // A link, written through to what it names: that must be writable, not the link's directory.
    if (exists && ::access(output.c_str(), W_OK) != 0)
      throw std::runtime_error(output + ": cannot write: " + std::strerror(errno));
  } else {
    check_name_length(output);
  }
  const fs::path dir =
      fs::path(output).has_parent_path() ? fs::path(output).parent_path() : fs::path(".");
  struct stat d {};
  if (::stat(dir.c_str(), &d) != 0 || !S_ISDIR(d.st_mode))
    throw std::runtime_error(output + ": cannot write: directory '" + dir.string() +
                             "' does not exist");
  if (!through && ::access(dir.c_str(), W_OK | X_OK) != 0)
    throw std::runtime_error(output + ": cannot write in directory '" + dir.string() +
                             "': " + std::strerror(errno));
  if (!exists || force) return;
  const FileKind found = sniff_file_kind(output);
  if (found != FileKind::empty && found != expected)
    throw UsageError(output + ": exists and is " + describe(found) + ", not " + describe(expected) +
                     "; choose another output or pass --force");
}

void check_report_path(const std::string& report, const std::vector<std::string>& inputs,
                       const std::vector<std::string>& outputs, bool force) {
  if (report.empty() || report == "-") return;
  for (const auto& output : outputs)
    if (same_file(report, output))
      throw UsageError(report + ": is both the report and an output of this run (" + output +
                       "); give --report another path");
  check_output_path(report, inputs, FileKind::json, force);
}

void check_output_directory(const std::string& dir) {
  if (dir.empty()) throw UsageError("an output directory is required (it is empty)");
  // The directory itself, or its nearest existing ancestor, in which it would be created.
  fs::path p = fs::path(dir).lexically_normal();
  std::error_code ec;
  while (!p.empty() && !fs::exists(fs::symlink_status(p, ec)) && p != p.parent_path())
    p = p.parent_path();
  if (p.empty()) p = ".";
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0)
    throw std::runtime_error(dir + ": cannot create the directory: '" + p.string() +
                             "': " + std::strerror(errno));
  if (!S_ISDIR(st.st_mode))
    throw UsageError(dir + ": '" + p.string() + "' exists and is not a directory");
  if (::access(p.c_str(), W_OK | X_OK) != 0)
    throw std::runtime_error(dir + ": cannot write in directory '" + p.string() +
                             "': " + std::strerror(errno));
}

namespace {
std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
}  // namespace

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
  static const auto table = make_crc_table();
  const auto* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ p[i]) & 0xffu] ^ (crc >> 8);
  return ~crc;
}

}  // namespace strider
