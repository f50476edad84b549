// The BVH parser: a cursor with line and column, one function per grammar rule, no recursion,
// and no allocation sized by what the header claims.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "strider/common/fileio.h"
#include "strider/motion/bvh.h"

namespace strider::motion {

namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}
bool is_inline_space(char c) { return c == ' ' || c == '\t' || c == '\f' || c == '\v'; }

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

// Quoted, escaped and shortened form of a token for error messages.
std::string describe(std::string_view token) {
  if (token.empty()) return "end of file";
  std::string out = "'";
  const std::size_t limit = 24;
  for (std::size_t i = 0; i < token.size() && i < limit; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (token.size() > limit) out += "...";
  return out + "'";
}

// Powers of ten that are exact doubles.
constexpr double kExactPowersOf10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                       1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                       1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// A plain decimal at p ([-]digits[.digits], at least one digit, followed by white space or the
// end) whose digits form an integer m <= 2^53 with at most 22 of them after the point: m and
// 10^k are exact doubles, so m / 10^k is one correctly rounded division, the value
// std::from_chars gives (Clinger's fast path). Sets `v` and returns the end of the number, or
// nullptr for anything else (exponents, longer mantissas, malformed text), which the caller
// hands to std::from_chars. Motion rows are almost all plain decimals: this halves their cost.
inline const char* parse_plain_decimal(const char* p, const char* end, double& v) {
  const char* q = p;
  const bool negative = q < end && *q == '-';
  q += negative;
  std::uint64_t m = 0;
  int digits = 0;
  while (q < end && static_cast<unsigned>(*q - '0') < 10) {
    m = m * 10 + static_cast<unsigned>(*q - '0');
    ++q;
    ++digits;
  }
  int fraction = 0;
  if (q < end && *q == '.') {
    const char* first = ++q;
    while (q < end && static_cast<unsigned>(*q - '0') < 10) {
      m = m * 10 + static_cast<unsigned>(*q - '0');
      ++q;
      ++digits;
    }
    fraction = static_cast<int>(q - first);
  }
  if (digits == 0 || digits > 19 || fraction > 22 || m > (std::uint64_t(1) << 53) ||
      (q < end && !is_space(*q)))
    return nullptr;
  const double d = static_cast<double>(m);
  const double value = fraction > 0 ? d / kExactPowersOf10[fraction] : d;
  v = negative ? -value : value;
  return q;
}

class Parser {
 public:
  Parser(std::string_view text, const std::string& name, const BvhLimits& limits)
      : begin_(text.data()),
        p_(text.data()),
        end_(text.data() + text.size()),
        line_start_(text.data()),
        name_(name),
        limits_(limits) {}

  BvhDocument parse() {
    check_encoding();
    parse_hierarchy();
    parse_motion();
    return std::move(doc_);
  }

 private:
  const char* begin_;
  const char* p_;
  const char* end_;
  const char* line_start_;
  int line_ = 1;
  const std::string& name_;
  const BvhLimits& limits_;
  BvhDocument doc_;

  [[noreturn]] void fail_at(const char* where, const std::string& message) const {
    // Line and column of `where` (which is at or after line_start_ on line_ in every use).
    const int column = static_cast<int>(where - line_start_) + 1;
    throw BvhError(name_, line_, column, message);
  }
  [[noreturn]] void fail(const std::string& message) const { fail_at(p_, message); }

  void newline_at(const char* q) {
    ++line_;
    line_start_ = q + 1;
  }

  void skip_space() {
    while (p_ < end_ && is_space(*p_)) {
      if (*p_ == '\n')
        newline_at(p_);
      else if (*p_ == '\r' && (p_ + 1 >= end_ || p_[1] != '\n'))
        newline_at(p_);
      ++p_;
    }
  }
  void skip_inline_space() {
    while (p_ < end_ && is_inline_space(*p_)) ++p_;
  }
  bool at_line_end() const { return p_ >= end_ || *p_ == '\n' || *p_ == '\r'; }
  // Consumes one line break if present.
  void consume_line_end() {
    if (p_ < end_ && *p_ == '\r') {
      if (p_ + 1 < end_ && p_[1] == '\n')
        ++p_;
      else {
        newline_at(p_);
        ++p_;
        return;
      }
    }
    if (p_ < end_ && *p_ == '\n') {
      newline_at(p_);
      ++p_;
    }
  }

  // The next whitespace-delimited token, without consuming it.
  std::string_view peek_token() const {
    const char* q = p_;
    while (q < end_ && !is_space(*q)) ++q;
    return {p_, static_cast<std::size_t>(q - p_)};
  }
  std::string_view next_token() {
    skip_space();
    auto t = peek_token();
    p_ += t.size();
    return t;
  }

  void expect_keyword(std::string_view keyword, const char* context) {
    skip_space();
    const char* at = p_;
    auto t = next_token();
    if (!iequals(t, keyword))
      fail_at(at, std::string("expected '") + std::string(keyword) + "'" + context + ", found " +
                      describe(t));
  }

  // Consumes `word` and a ':', spelt "word:", "word :" or "word:VALUE" (the value is left).
  void expect_label(std::string_view word, const char* label) {
    skip_space();
    const char* at = p_;
    const auto t = peek_token();
    if (t.size() >= word.size() && iequals(t.substr(0, word.size()), word)) {
      p_ += word.size();
      skip_inline_space();
      if (p_ < end_ && *p_ == ':') {
        ++p_;
        return;
      }
    }
    fail_at(at, std::string("expected '") + label + "', found " + describe(t));
  }

  void check_encoding() {
    const auto n = static_cast<std::size_t>(end_ - begin_);
    if (n >= 2 && ((static_cast<unsigned char>(begin_[0]) == 0xff &&
                    static_cast<unsigned char>(begin_[1]) == 0xfe) ||
                   (static_cast<unsigned char>(begin_[0]) == 0xfe &&
                    static_cast<unsigned char>(begin_[1]) == 0xff)))
      fail("the file is UTF-16 text; save it as UTF-8 or ASCII");
    if (n >= 3 && static_cast<unsigned char>(begin_[0]) == 0xef &&
        static_cast<unsigned char>(begin_[1]) == 0xbb &&
        static_cast<unsigned char>(begin_[2]) == 0xbf) {
      p_ += 3;
      line_start_ = p_;
    }
    const auto head = std::min<std::size_t>(static_cast<std::size_t>(end_ - p_), 4096);
    const char* nul = static_cast<const char*>(std::memchr(p_, 0, head));
    if (nul != nullptr) {
      // Report the NUL where it is: walk to it so line and column are right.
      while (p_ < nul) {
        if (*p_ == '\n' || (*p_ == '\r' && p_ + 1 < end_ && p_[1] != '\n')) newline_at(p_);
        ++p_;
      }
      fail("NUL byte: this is binary data or UTF-16 text, not a BVH file");
    }
  }

  double parse_number(const char* what) {
    skip_space();
    const char* start = p_;
    const char* q = p_;
    if (q < end_ && *q == '+') ++q;
    double v = 0;
    auto [ptr, ec] = std::from_chars(q, end_, v);
    if (ec == std::errc::result_out_of_range)
      fail_at(start,
              std::string("number out of range for ") + what + ": " + describe(peek_token()));
    if (ec != std::errc() || (ptr < end_ && !is_space(*ptr)) ||
        (q != start && q < end_ && *q == '-'))
      fail_at(start,
              std::string("expected a number for ") + what + ", found " + describe(peek_token()));
    if (!std::isfinite(v))
      fail_at(start, std::string("expected a finite number for ") + what + ", found " +
                         describe(peek_token()));
    p_ = ptr;
    return v;
  }

  long long parse_count(const char* what, long long max) {
    skip_space();
    const char* start = p_;
    auto t = peek_token();
    long long v = 0;
    auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec == std::errc::result_out_of_range || (ec == std::errc() && v > max))
      fail_at(start, std::string(what) + " " + describe(t) + " is too large (limit " +
                         std::to_string(max) + ")");
    if (ec != std::errc() || ptr != t.data() + t.size() || v < 0)
      fail_at(start, std::string("expected a non-negative integer for ") + what + ", found " +
                         describe(t));
    p_ += t.size();
    return v;
  }

  // Rest of the line, trimmed; a trailing '{' is left for the caller to see.
  std::string parse_name(const char* keyword) {
    skip_inline_space();
    const char* start = p_;
    const char* q = p_;
    while (q < end_ && *q != '\n' && *q != '\r') ++q;
    const char* stop = q;
    while (stop > start && is_inline_space(stop[-1])) --stop;
    const char* after = stop;  // where the cursor goes: the end of the name, or a trailing '{'
    if (stop > start && stop[-1] == '{') {
      after = --stop;
      while (stop > start && is_inline_space(stop[-1])) --stop;
    }
    if (stop == start) fail_at(start, std::string("expected a joint name after ") + keyword);
    if (static_cast<std::size_t>(stop - start) > limits_.max_name_length)
      fail_at(start,
              "joint name longer than " + std::to_string(limits_.max_name_length) + " bytes");
    std::string name(start, stop);
    for (char c : name) {
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t')
        fail_at(start, "control character in joint name " + describe(name));
      if (c == '{' || c == '}')
        fail_at(start, "joint name " + describe(name) + " contains a brace");
    }
    p_ = after;
    return name;
  }

  int add_node(BvhJoint joint) {
    if (static_cast<int>(doc_.joints.size()) >= limits_.max_joints)
      fail("more than " + std::to_string(limits_.max_joints) + " joints and End Sites");
    doc_.joints.push_back(std::move(joint));
    return static_cast<int>(doc_.joints.size()) - 1;
  }

  vec3 parse_offset() {
    expect_keyword("OFFSET", "");
    vec3 v;
    v.x = parse_number("OFFSET x");
    v.y = parse_number("OFFSET y");
    v.z = parse_number("OFFSET z");
    return v;
  }

  void parse_channels(BvhJoint& joint) {
    const long long n = parse_count("the CHANNELS count", 6);
    bool seen[6] = {false, false, false, false, false, false};
    for (long long i = 0; i < n; ++i) {
      skip_space();
      const char* at = p_;
      auto t = next_token();
      int found = -1;
      for (int c = 0; c < 6; ++c)
        if (iequals(t, to_string(static_cast<Channel>(c)))) found = c;
      if (found < 0) {
        if (t.empty() || iequals(t, "JOINT") || iequals(t, "End") || t == "}" ||
            iequals(t, "OFFSET"))
          fail_at(at, "CHANNELS " + std::to_string(n) + " lists only " + std::to_string(i) +
                          " channel names, found " + describe(t));
        fail_at(
            at,
            "unknown channel name " + describe(t) +
                " (expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation)");
      }
      if (seen[found]) fail_at(at, "channel " + describe(t) + " repeated in one joint");
      seen[found] = true;
      joint.channels.push_back(static_cast<Channel>(found));
    }
    skip_inline_space();
    if (!at_line_end()) {
      auto t = peek_token();
      for (int c = 0; c < 6; ++c)
        if (iequals(t, to_string(static_cast<Channel>(c))))
          fail("more channel names than CHANNELS " + std::to_string(n) + " declares, found " +
               describe(t));
    }
  }

  // Opens a joint block after its name: '{', OFFSET, optional CHANNELS.
  void open_joint(int index) {
    expect_keyword("{", " to open the joint block");
    doc_.joints[index].offset = parse_offset();
    skip_space();
    if (iequals(peek_token(), "CHANNELS")) {
      next_token();
      parse_channels(doc_.joints[index]);
    }
  }

  void parse_end_site(int parent) {
    skip_space();
    const char* at = p_;
    auto t = next_token();
    if (!iequals(t, "Site")) fail_at(at, "expected 'Site' after 'End', found " + describe(t));
    BvhJoint site;
    site.parent = parent;
    site.end_site = true;
    expect_keyword("{", " to open the End Site block");
    site.offset = parse_offset();
    skip_space();
    if (iequals(peek_token(), "CHANNELS")) fail("an End Site cannot have CHANNELS");
    expect_keyword("}", " to close the End Site");
    add_node(std::move(site));
  }

  void parse_hierarchy() {
    expect_keyword("HIERARCHY", " at the start of a BVH file");
    std::vector<int> open;  // the joint blocks not yet closed, innermost last
    for (;;) {
      skip_space();
      const char* at = p_;
      auto t = next_token();
      if (open.empty()) {
        if (iequals(t, "MOTION")) {
          if (doc_.joints.empty()) fail_at(at, "MOTION before any ROOT");
          return;
        }
        if (!iequals(t, "ROOT"))
          fail_at(at, std::string(doc_.joints.empty() ? "expected 'ROOT'"
                                                      : "expected 'ROOT' or 'MOTION'") +
                          ", found " + describe(t));
        BvhJoint root;
        root.name = parse_name("ROOT");
        open.push_back(add_node(std::move(root)));
        open_joint(open.back());
        continue;
      }
      if (iequals(t, "JOINT")) {
        if (static_cast<int>(open.size()) >= limits_.max_depth)
          fail_at(at, "joints nested deeper than " + std::to_string(limits_.max_depth) + " levels");
        BvhJoint joint;
        joint.parent = open.back();
        joint.name = parse_name("JOINT");
        open.push_back(add_node(std::move(joint)));
        open_joint(open.back());
      } else if (iequals(t, "End")) {
        parse_end_site(open.back());
      } else if (t == "}") {
        open.pop_back();
      } else if (iequals(t, "CHANNELS")) {
        fail_at(at, "CHANNELS must come right after the joint's OFFSET, once");
      } else if (iequals(t, "OFFSET")) {
        fail_at(at, "a second OFFSET in one joint");
      } else if (t.empty()) {
        fail_at(at, "unexpected end of file: " + std::to_string(open.size()) +
                        " joint block(s) not closed with '}'");
      } else if (iequals(t, "MOTION")) {
        fail_at(at, "MOTION inside a joint block: " + std::to_string(open.size()) +
                        " block(s) not closed with '}'");
      } else {
        fail_at(at, "expected 'JOINT', 'End Site' or '}', found " + describe(t));
      }
    }
  }

  void parse_motion() {
    doc_.renumber_channels();
    expect_label("Frames", "Frames:");
    skip_space();
    const char* frames_at = p_;
    const long long frames = parse_count("Frames", 100000000);
    if (doc_.channel_count == 0 && frames > 0)
      fail_at(frames_at, "Frames: " + std::to_string(frames) +
                             " but no joint has CHANNELS, so there is no motion data");
    skip_space();
    const char* at = p_;
    if (!iequals(next_token(), "Frame")) {
      p_ = at;
      fail("expected 'Frame Time:', found " + describe(peek_token()));
    }
    expect_label("Time", "Frame Time:");
    skip_space();
    at = p_;
    const double frame_time = parse_number("Frame Time");
    if (!(frame_time > 0))
      fail_at(at, "Frame Time must be positive, found " + describe(std::string_view(at, p_ - at)));
    skip_inline_space();
    if (!at_line_end()) fail("unexpected " + describe(peek_token()) + " after the frame time");
    consume_line_end();

    doc_.frame_count = static_cast<int>(frames);
    doc_.frame_time = frame_time;
    const auto channels = static_cast<std::size_t>(doc_.channel_count);
    // Never trust the header for the allocation: each value takes at least two bytes.
    const auto remaining = static_cast<std::size_t>(end_ - p_);
    const std::size_t claimed = static_cast<std::size_t>(frames) * channels;
    doc_.motion.reserve(std::min(claimed, remaining / 2 + 1));
    for (long long f = 0; channels > 0 && f < frames; ++f) parse_row(f, frames);
    skip_space();
    if (p_ < end_)
      fail("unexpected " + describe(peek_token()) + " after the last of " + std::to_string(frames) +
           " frames (the Frames count is smaller than the data)");
  }

  void parse_row(long long f, long long frames) {
    // Skip blank lines between rows.
    for (;;) {
      skip_inline_space();
      if (p_ >= end_)
        fail("the file ends after " + std::to_string(f) + " of the " + std::to_string(frames) +
             " frames that 'Frames:' declares");
      if (*p_ == '\n' || *p_ == '\r')
        consume_line_end();
      else
        break;
    }
    const int expected = doc_.channel_count;
    int count = 0;
    for (;;) {
      skip_inline_space();
      if (at_line_end()) break;
      if (count == expected)
        fail("frame " + std::to_string(f + 1) + " has more than " + std::to_string(expected) +
             " values, found " + describe(peek_token()));
      double v;
      if (const char* after = parse_plain_decimal(p_, end_, v)) {
        doc_.motion.push_back(v);
        p_ = after;
        ++count;
        continue;
      }
      const char* start = p_;
      const char* q = p_;
      if (*q == '+') ++q;
      auto [ptr, ec] = std::from_chars(q, end_, v);
      if (ec != std::errc() || (ptr < end_ && !is_space(*ptr)) || (q != start && *q == '-') ||
          !std::isfinite(v))
        fail_at(start,
                std::string(ec == std::errc::result_out_of_range     ? "number out of range"
                            : ec == std::errc() && !std::isfinite(v) ? "expected a finite number"
                                                                     : "expected a number") +
                    " in frame " + std::to_string(f + 1) + ", found " + describe(peek_token()));
      doc_.motion.push_back(v);
      p_ = ptr;
      ++count;
    }
    if (count < expected)
      fail("frame " + std::to_string(f + 1) + " has " + std::to_string(count) +
           " values, expected " + std::to_string(expected));
    consume_line_end();
  }
};

}  // namespace

BvhDocument parse_bvh(std::string_view text, const std::string& source_name,
                      const BvhLimits& limits) {
  return Parser(text, source_name, limits).parse();
}

BvhDocument read_bvh_file(const std::string& path, const BvhLimits& limits) {
  const std::string name = input_name(path);
  std::string text;
  try {
    // A BVH starts with HIERARCHY (after a byte order mark and white space): anything else is
    // reported by the parser from the first bytes, so `yes |` or /dev/zero is not read whole.
    text = read_text_file(path, kMaxInputBytes, [&](std::string_view head) {
      std::string_view s = head;
      if (s.substr(0, 3) == "\xEF\xBB\xBF") s.remove_prefix(3);
      while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
      if (s.empty() || (s.size() >= 9 && iequals(s.substr(0, 9), "HIERARCHY"))) return;
      if (s.size() < 9 && iequals(s, std::string_view("HIERARCHY").substr(0, s.size()))) return;
      parse_bvh(head, name, limits);  // throws at the first token
    });
  } catch (const BvhError&) {
    throw;
  } catch (const std::exception& e) {
    throw BvhError(name, 0, 0, e.what());
  }
  return parse_bvh(text, name, limits);
}

}  // namespace strider::motion
