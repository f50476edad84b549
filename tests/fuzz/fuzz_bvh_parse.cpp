// libFuzzer harness for strider::parse_bvh and strider::write_bvh.
//
// For every input:
// - parse_bvh must either return a document or throw strider::BvhError; any other exception
//   type aborts.
// - A returned document must satisfy the model's invariants (parents before children, channel
//   numbering, motion size, finite values, positive frame time, End Sites without names or
//   channels), and write_bvh followed by parse_bvh must reproduce it exactly: same joints,
//   names, parents, offsets, channel lists, frame count, frame time and bit-identical motion
//   values. Any difference aborts with a description on stderr.
// - A BvhError's what() must be "SOURCE:LINE:COL: message" with LINE >= 1 and COL >= 1, agreeing
//   with file(), line() and column(); LINE must not exceed the number of lines in the input.
//
// The input bytes are passed to the parser as they are (no copy, no terminator), so ASan sees
// any read past the end of the buffer.
//
// Known findings can be set aside so that a run goes past them: STRIDER_FUZZ_SUPPRESS is a
// comma-separated list of these names (unset: every check is on).
//   nul-column     no COL bound check on the "NUL byte" error (its line/column walk counts only
//                  LF, not a lone CR)
//   brace-name     no abort when the reparse fails and a joint name ends in '{' (such a name is
//                  accepted but written as "JOINT name{" + "{", which reads back differently)
//   lying-frames   no abort, and no write, for a document with more frames than input lines (a
//                  zero-channel file may claim up to 100000000 frames with no rows)
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>

#include "strider/motion/bvh.h"

namespace {

const std::string kSourceName = "fuzz-input.bvh";

struct Suppressions {
  bool nul_column = false, brace_name = false, lying_frames = false;
};
Suppressions g_suppress;

void read_suppressions() {
  const char* env = std::getenv("STRIDER_FUZZ_SUPPRESS");
  if (env == nullptr) return;
  std::string_view rest(env);
  while (!rest.empty()) {
    const auto comma = rest.find(',');
    const std::string_view name = rest.substr(0, comma);
    rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    if (name.empty()) continue;
    if (name == "nul-column")
      g_suppress.nul_column = true;
    else if (name == "brace-name")
      g_suppress.brace_name = true;
    else if (name == "lying-frames")
      g_suppress.lying_frames = true;
    else {
      std::fprintf(stderr, "fuzz_bvh_parse: unknown name '%.*s' in STRIDER_FUZZ_SUPPRESS\n",
                   static_cast<int>(name.size()), name.data());
      std::exit(2);
    }
    std::fprintf(stderr, "fuzz_bvh_parse: suppressing known finding '%.*s'\n",
                 static_cast<int>(name.size()), name.data());
  }
}

[[noreturn]] void fail(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "\n*** fuzz_bvh_parse invariant violated: %s\n", what);
  if (!detail.empty()) std::fprintf(stderr, "*** %s\n", detail.c_str());
  std::fflush(stderr);
  std::abort();
}

std::uint64_t bits(double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, sizeof u);
  return u;
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g (0x%016llx)", v, static_cast<unsigned long long>(bits(v)));
  return buf;
}

// Escaped, shortened form of bytes for diagnostics.
std::string escaped(std::string_view s, std::size_t limit = 200) {
  std::string out;
  for (std::size_t i = 0; i < s.size() && i < limit; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  if (s.size() > limit) out += "...";
  return out;
}

void check_document(const strider::motion::BvhDocument& d, const char* which) {
  const std::string w = which;
  int next_channel = 0;
  for (std::size_t i = 0; i < d.joints.size(); ++i) {
    const auto& j = d.joints[i];
    const std::string at = w + " joint " + std::to_string(i);
    if (j.parent < -1 || j.parent >= static_cast<int>(i))
      fail("parent index not before the child", at + " parent " + std::to_string(j.parent));
    if (j.parent >= 0 && d.joints[j.parent].end_site) fail("End Site has a child", at);
    if (j.end_site) {
      if (!j.name.empty()) fail("End Site has a name", at + " '" + escaped(j.name) + "'");
      if (!j.channels.empty()) fail("End Site has channels", at);
      if (j.parent < 0) fail("End Site at the top level", at);
    } else if (j.name.empty()) {
      fail("joint without a name", at);
    }
    if (j.channels.size() > 6) fail("more than 6 channels", at);
    if (j.first_channel != next_channel)
      fail("first_channel out of step", at + " first_channel " + std::to_string(j.first_channel) +
                                            " expected " + std::to_string(next_channel));
    next_channel += static_cast<int>(j.channels.size());
    if (!std::isfinite(j.offset.x) || !std::isfinite(j.offset.y) || !std::isfinite(j.offset.z))
      fail("non-finite OFFSET", at);
  }
  if (d.joints.empty()) fail("document without joints", w);
  if (d.joints[0].parent != -1) fail("first node is not a ROOT", w);
  if (d.channel_count != next_channel)
    fail("channel_count differs from the channel lists",
         w + " channel_count " + std::to_string(d.channel_count) + " sum " +
             std::to_string(next_channel));
  if (d.frame_count < 0) fail("negative frame count", w);
  if (d.motion.size() !=
      static_cast<std::size_t>(d.frame_count) * static_cast<std::size_t>(d.channel_count))
    fail("motion size is not frame_count x channel_count",
         w + " size " + std::to_string(d.motion.size()) + " frames " +
             std::to_string(d.frame_count) + " channels " + std::to_string(d.channel_count));
  if (!(d.frame_time > 0) || !std::isfinite(d.frame_time))
    fail("frame time not positive and finite", w + " " + num(d.frame_time));
  for (std::size_t k = 0; k < d.motion.size(); ++k)
    if (!std::isfinite(d.motion[k]))
      fail("non-finite motion value", w + " index " + std::to_string(k));
}

void compare_vec3(const strider::motion::vec3& a, const strider::motion::vec3& b,
                  const std::string& at) {
  if (bits(a.x) != bits(b.x) || bits(a.y) != bits(b.y) || bits(a.z) != bits(b.z))
    fail("round trip changed an OFFSET", at + ": " + num(a.x) + " " + num(a.y) + " " + num(a.z) +
                                             " became " + num(b.x) + " " + num(b.y) + " " +
                                             num(b.z));
}

void compare_documents(const strider::motion::BvhDocument& a,
                       const strider::motion::BvhDocument& b) {
  if (a.joints.size() != b.joints.size())
    fail("round trip changed the number of joints",
         std::to_string(a.joints.size()) + " became " + std::to_string(b.joints.size()));
  for (std::size_t i = 0; i < a.joints.size(); ++i) {
    const auto& x = a.joints[i];
    const auto& y = b.joints[i];
    const std::string at = "joint " + std::to_string(i);
    if (x.name != y.name)
      fail("round trip changed a joint name",
           at + ": '" + escaped(x.name) + "' became '" + escaped(y.name) + "'");
    if (x.parent != y.parent)
      fail("round trip changed a parent",
           at + ": " + std::to_string(x.parent) + " became " + std::to_string(y.parent));
    if (x.end_site != y.end_site) fail("round trip changed an End Site flag", at);
    compare_vec3(x.offset, y.offset, at);
    if (x.channels != y.channels) fail("round trip changed a channel list", at);
    if (x.first_channel != y.first_channel) fail("round trip changed first_channel", at);
  }
  if (a.frame_count != b.frame_count)
    fail("round trip changed the frame count",
         std::to_string(a.frame_count) + " became " + std::to_string(b.frame_count));
  if (bits(a.frame_time) != bits(b.frame_time))
    fail("round trip changed the frame time", num(a.frame_time) + " became " + num(b.frame_time));
  if (a.channel_count != b.channel_count) fail("round trip changed channel_count");
  if (a.motion.size() != b.motion.size()) fail("round trip changed the number of motion values");
  for (std::size_t k = 0; k < a.motion.size(); ++k)
    if (bits(a.motion[k]) != bits(b.motion[k]))
      fail("round trip changed a motion value",
           "index " + std::to_string(k) + ": " + num(a.motion[k]) + " became " + num(b.motion[k]));
}

// Number of lines the way the parser counts them: LF, CRLF and a lone CR each end a line.
long long count_lines(std::string_view s) {
  long long lines = 1;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\n')
      ++lines;
    else if (s[i] == '\r' && (i + 1 >= s.size() || s[i + 1] != '\n'))
      ++lines;
  }
  return lines;
}

// Length in bytes of line `line` (1-based, line ends not counted, a UTF-8 byte order mark not
// part of line 1), or -1 if there is no such line.
long long line_length(std::string_view s, long long line) {
  std::size_t i = 0;
  if (s.size() >= 3 && s.compare(0, 3, "\xef\xbb\xbf") == 0) i = 3;
  long long current = 1;
  std::size_t start = i;
  for (; i < s.size(); ++i) {
    const bool lf = s[i] == '\n';
    const bool cr = s[i] == '\r';
    if (!lf && !cr) continue;
    const std::size_t stop = i;
    if (cr && i + 1 < s.size() && s[i + 1] == '\n') ++i;
    if (current == line) return static_cast<long long>(stop - start);
    ++current;
    start = i + 1;
  }
  return current == line ? static_cast<long long>(s.size() - start) : -1;
}

// Parses a decimal integer >= 1 at s[pos..], advancing pos; -1 if there is none.
long long parse_positive(const std::string& s, std::size_t& pos) {
  const std::size_t start = pos;
  long long v = 0;
  while (pos < s.size() && s[pos] >= '0' && s[pos] <= '9' && pos - start < 12)
    v = v * 10 + (s[pos++] - '0');
  if (pos == start || s[start] == '0') return -1;
  return v;
}

void check_error(const strider::motion::BvhError& e, std::string_view input) {
  const std::string what = e.what();
  const std::string detail = "what(): " + escaped(what, 400);
  if (what.compare(0, kSourceName.size(), kSourceName) != 0 || what.size() <= kSourceName.size() ||
      what[kSourceName.size()] != ':')
    fail("BvhError::what() does not begin with 'SOURCE:'", detail);
  std::size_t pos = kSourceName.size() + 1;
  const long long line = parse_positive(what, pos);
  if (line < 1 || pos >= what.size() || what[pos] != ':')
    fail("BvhError::what() lacks a LINE >= 1", detail);
  ++pos;
  const long long column = parse_positive(what, pos);
  if (column < 1 || pos >= what.size() || what[pos] != ':')
    fail("BvhError::what() lacks a COL >= 1", detail);
  ++pos;
  if (pos + 1 >= what.size() || what[pos] != ' ')
    fail("BvhError::what() has no message after 'SOURCE:LINE:COL: '", detail);
  if (e.file() != kSourceName) fail("BvhError::file() is not the source name", detail);
  if (e.line() != line || e.column() != column)
    fail(
        "BvhError::line()/column() disagree with what()",
        detail + " line() " + std::to_string(e.line()) + " column() " + std::to_string(e.column()));
  if (line > count_lines(input))
    fail("BvhError LINE beyond the last line of the input",
         detail + " (input has " + std::to_string(count_lines(input)) + " lines)");
  // Column 1 is the line's first byte; one past its last byte is the end of the line.
  if (g_suppress.nul_column && what.find("NUL byte") != std::string::npos) return;
  const long long length = line_length(input, line);
  if (column > length + 1)
    fail("BvhError COL beyond the end of its line",
         detail + " (line " + std::to_string(line) + " has " + std::to_string(length) + " bytes)");
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  read_suppressions();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  strider::motion::BvhDocument doc;
  try {
    doc = strider::motion::parse_bvh(input, kSourceName);
  } catch (const strider::motion::BvhError& e) {
    check_error(e, input);
    return 0;
  } catch (const std::exception& e) {
    fail("parse_bvh threw an exception that is not a BvhError", e.what());
  } catch (...) {
    fail("parse_bvh threw a non-std::exception");
  }
  check_document(doc, "parsed");
  // Each motion row sits on its own line, so a document cannot hold more frames than the input
  // has lines; more means the parser believed a lying Frames count (and writing the document
  // out would do work and allocate memory sized by that count).
  if (static_cast<long long>(doc.frame_count) > count_lines(input)) {
    if (g_suppress.lying_frames && doc.channel_count == 0) return 0;
    fail("frame count larger than the number of input lines (Frames count not backed by data)",
         "frames " + std::to_string(doc.frame_count) + ", channels " +
             std::to_string(doc.channel_count) + ", input lines " +
             std::to_string(count_lines(input)));
  }

  const std::string text = strider::motion::write_bvh(doc);
  strider::motion::BvhDocument again;
  try {
    again = strider::motion::parse_bvh(text, "written.bvh");
  } catch (const std::exception& e) {
    if (g_suppress.brace_name)
      for (const auto& j : doc.joints)
        if (!j.name.empty() && j.name.back() == '{') return 0;
    fail("parse_bvh rejected the output of write_bvh",
         std::string(e.what()) + "\n*** written text: " + escaped(text, 600));
  } catch (...) {
    fail("parse_bvh threw a non-std::exception on the output of write_bvh");
  }
  check_document(again, "reparsed");
  compare_documents(doc, again);
  return 0;
}
