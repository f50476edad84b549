#pragma once
// File I/O shared by libmotion and libnn (and knowing neither): bounded whole-file reads, writes
// that never leave a partial file, the checks every tool makes on its output paths, and CRC-32.
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace strider {

// The most any read takes in (a regular file or standard input): 4 GiB. A BVH of several GB
// reads; an endless stream (`yes |`, /dev/zero) stops with an error at this size.
inline constexpr std::uint64_t kMaxInputBytes = std::uint64_t(4) << 30;
// The most a JSON file (configs, path specs, skeleton profiles) may hold: 16 MiB.
inline constexpr std::uint64_t kMaxJsonBytes = std::uint64_t(16) << 20;
// How many leading bytes `read_text_file` hands to its head check (fewer if the file is shorter).
inline constexpr std::size_t kHeadBytes = 4096;

// How messages name an input path: "<stdin>" for "-" (read_text_file's standard input).
inline std::string input_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

// `message` as an error about `path`: prefixed with input_name(path) and ": " unless it starts
// with them already (a message from a function that knows no file: resampling, leg length).
inline std::string about_file(const std::string& path, const std::string& message) {
  const std::string name = input_name(path) + ":";
  return message.rfind(name, 0) == 0 ? message : name + " " + message;
}

// A usage mistake found after option parsing (an output that would destroy an input, ...): the
// tools report it with exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads a whole file, or stdin for "-", of at most `max_bytes` bytes. When `check_head` is
// given it is called with the first kHeadBytes bytes (all of them for a shorter input) before
// the rest is read, so a file of the wrong kind is rejected without reading it whole; whatever
// it throws propagates. Throws std::runtime_error("cannot open: ...", "is a directory, not a
// file", "larger than the N MiB limit ...") and the like, without the path (callers put the path
// in front).
std::string read_text_file(const std::string& path, std::uint64_t max_bytes = kMaxInputBytes,
                           const std::function<void(std::string_view head)>& check_head = {});

// Writes bytes to `path` through a temporary file `.NAME.tmp-PID-XXXXXX` in the same directory
// renamed into place, so a failed write never leaves a partial file ("-" writes stdout). A symbolic
// link (/dev/stdout, /proc/self/fd/N, a link to a regular file), a device or a FIFO is opened and
// written through, never renamed over. A name too long to take the temporary suffix gets a shorter
// temporary name (its first bytes and a CRC-32 of the whole name). SIGINT and SIGTERM during the
// write remove the temporary file before the process ends (the signal is then re-raised with its
// default action). SIGKILL cannot be caught: its temporary file stays until the next write of the
// same target, which removes the temporary files of that target left by processes no longer
// running. Throws std::runtime_error naming the path.
void write_file_atomic(const std::string& path, std::string_view bytes);
// The same with the bytes produced in pieces: `produce` calls `put` for each piece, in order.
// An exception from `produce` removes the temporary file and propagates.
void write_file_atomic(
    const std::string& path,
    const std::function<void(const std::function<void(std::string_view)>& put)>& produce);

// What this process has put in place, so that a run that fails after writing leaves nothing
// behind: every regular file write_file_atomic renamed into place (not stdout, devices or FIFOs)
// and every directory create_output_directory created, in order. Thread-safe.
std::vector<std::string> committed_outputs();
// Removes the committed outputs, newest first (a directory only when it is empty), and forgets
// them. Returns how many it removed. Never throws.
int remove_committed_outputs() noexcept;
// Forgets the committed outputs, so that remove_committed_outputs keeps them (motion-train's
// per-epoch checkpoints, which --resume continues from after a later failure).
void keep_committed_outputs();

// Creates the directory `dir` and its missing parents, recording each one created among the
// committed outputs. Throws std::runtime_error naming `dir`.
void create_output_directory(const std::string& dir);

// The deepest nesting of arrays and objects a JSON text may have: 256 levels. Every JSON reader
// checks it (parse_json), so that no value is too deep to print or destroy.
inline constexpr int kMaxJsonDepth = 256;
// Throws std::runtime_error("nested deeper than 256 levels (at byte N)") when `text` nests arrays
// and objects deeper than kMaxJsonDepth. A linear scan that skips strings; it does not validate.
void check_json_depth(std::string_view text);
// Parses a JSON text (nlohmann::json or nlohmann::ordered_json) after check_json_depth. Throws
// what those throw, without a path (callers put the path in front).
template <class Json = nlohmann::json>
Json parse_json(std::string_view text) {
  check_json_depth(text);
  return Json::parse(text.begin(), text.end());
}
// The text every JSON writer writes (reports, --json, pages, --print-config): `indent` as
// nlohmann's dump, and a byte that is not UTF-8 (a Latin-1 joint or file name, "T\xeate")
// replaced by U+FFFD, so that a name in another encoding never fails the write. Replaced rather
// than escaped: the bytes' encoding is unknown (reading them as Latin-1 would be a guess) and the
// text tools keep the exact bytes.
template <class Json>
std::string json_text(const Json& value, int indent = -1) {
  return value.dump(indent, ' ', false, Json::error_handler_t::replace);
}
// A JSON value as messages quote it: compact, invalid UTF-8 replaced, cut to `max_chars`
// characters ending in "..." when longer, so that no message embeds a whole large value.
std::string json_excerpt(const nlohmann::json& value, std::size_t max_chars = 80);

// Reads and parses a JSON object file of at most kMaxJsonBytes (parse_json); `what` names it in
// errors ("the prep config"). Throws std::runtime_error "PATH: cannot read WHAT: ..." or "PATH:
// WHAT must be a JSON object".
nlohmann::json read_json_object(const std::string& path, const std::string& what);

// The kinds of file the tools write, told apart by their first bytes.
enum class FileKind { empty, bvh, clip_set, checkpoint, png, svg, gif, webp, json, csv, other };
// The kind of an existing regular file from its first bytes (BVH "HIERARCHY" after an optional
// byte order mark and white space, the clip-set and checkpoint magics, PNG, GIF, WebP, SVG/XML, a
// JSON object or array, a loss CSV "epoch,"). Returns FileKind::empty for an empty or unreadable
// file.
FileKind sniff_file_kind(const std::string& path);
// "a BVH file", "a clip set", ... for messages.
const char* describe(FileKind kind);

// Checks, before any work starts, that a tool may write `output` (a file of kind `expected`): "-"
// (stdout) and existing devices or FIFOs always pass; a symbolic link must name a writable file (or
// nothing yet). Otherwise the directory must exist and be writable, the file name no longer than
// its file system allows (NAME_MAX), `output` must not be a directory, and it must not be one of
// `inputs` (same path, or the same file by device and inode); unless `force`, an existing non-empty
// file must be of the expected kind. Throws UsageError naming the output for an input or a file of
// another kind (exit code 2), std::runtime_error naming it for a missing or unwritable directory
// (exit 1).
void check_output_path(const std::string& output, const std::vector<std::string>& inputs,
                       FileKind expected, bool force);

// Checks a --report path before any work: nothing for "" (no report) or "-" (stdout); a report
// that is one of the run's `outputs` (same path or file) is refused with UsageError "REPORT: is
// both the report and an output of this run (OUTPUT)"; otherwise check_output_path(report,
// inputs, FileKind::json, force).
void check_report_path(const std::string& report, const std::vector<std::string>& inputs,
                       const std::vector<std::string>& outputs, bool force);

// The same check for a directory a tool writes files into (`--export-bvh DIR`): `dir` must be an
// existing writable directory, or not exist with its nearest existing ancestor a writable
// directory. Throws UsageError naming it when it is an existing non-directory (exit code 2),
// std::runtime_error naming it when it cannot be created or written (exit code 1).
void check_output_directory(const std::string& dir);

// CRC-32 (IEEE 802.3, the zlib polynomial), continuing from `crc` (0 to start).
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

}  // namespace strider
