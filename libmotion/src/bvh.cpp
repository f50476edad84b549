// BVH document helpers, the exact writer and file I/O.
#include <charconv>

#include "strider/motion/bvh.h"

#include "strider/common/fileio.h"

namespace strider::motion {

const char* to_string(Channel c) {
  switch (c) {
    case Channel::Xposition:
      return "Xposition";
    case Channel::Yposition:
      return "Yposition";
    case Channel::Zposition:
      return "Zposition";
    case Channel::Xrotation:
      return "Xrotation";
    case Channel::Yrotation:
      return "Yrotation";
    case Channel::Zrotation:
      return "Zrotation";
  }
  return "?";
}

namespace {
std::string located(const std::string& file, int line, int column, const std::string& message) {
  if (line <= 0) return file + ": " + message;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + message;
}
}  // namespace

BvhError::BvhError(std::string file, int line, int column, const std::string& message)
    : std::runtime_error(located(file, line, column, message)),
      file_(std::move(file)),
      line_(line),
      column_(column) {}

int BvhDocument::joint_count() const {
  int n = 0;
  for (const auto& j : joints) n += j.end_site ? 0 : 1;
  return n;
}

int BvhDocument::end_site_count() const { return static_cast<int>(joints.size()) - joint_count(); }

int BvhDocument::find_joint(std::string_view name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (!joints[i].end_site && joints[i].name == name) return static_cast<int>(i);
  return -1;
}

void BvhDocument::renumber_channels() {
  int next = 0;
  for (auto& j : joints) {
    j.first_channel = next;
    next += static_cast<int>(j.channels.size());
  }
  channel_count = next;
}

namespace {

void append_number(std::string& out, double v) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  (void)ec;  // 32 bytes always hold a shortest double
  out.append(buf, ptr);
}

void append_indent(std::string& out, std::size_t depth) { out.append(depth, '\t'); }

void append_offset(std::string& out, std::size_t depth, vec3 o) {
  append_indent(out, depth);
  out += "OFFSET ";
  append_number(out, o.x);
  out += ' ';
  append_number(out, o.y);
  out += ' ';
  append_number(out, o.z);
  out += '\n';
}

}  // namespace

std::string write_bvh(const BvhDocument& doc) {
  std::string out;
  out.reserve(doc.joints.size() * 96 + doc.motion.size() * 10 + 64);
  out += "HIERARCHY\n";
  std::vector<int> open;  // joints whose block is open, innermost last
  auto close_to = [&](int parent) {
    while (!open.empty() && open.back() != parent) {
      open.pop_back();
      append_indent(out, open.size());
      out += "}\n";
    }
  };
  for (std::size_t i = 0; i < doc.joints.size(); ++i) {
    const BvhJoint& j = doc.joints[i];
    close_to(j.parent);
    const std::size_t depth = open.size();
    append_indent(out, depth);
    if (j.end_site) {
      out += "End Site\n";
      append_indent(out, depth);
      out += "{\n";
      append_offset(out, depth + 1, j.offset);
      append_indent(out, depth);
      out += "}\n";
      continue;
    }
    out += j.parent < 0 ? "ROOT " : "JOINT ";
    out += j.name;
    out += '\n';
    append_indent(out, depth);
    out += "{\n";
    append_offset(out, depth + 1, j.offset);
    append_indent(out, depth + 1);
    out += "CHANNELS ";
    out += std::to_string(j.channels.size());
    for (Channel c : j.channels) {
      out += ' ';
      out += to_string(c);
    }
    out += '\n';
    open.push_back(static_cast<int>(i));
  }
  close_to(-1);
  out += "MOTION\nFrames: ";
  out += std::to_string(doc.frame_count);
  out += "\nFrame Time: ";
  append_number(out, doc.frame_time);
  out += '\n';
  for (int f = 0; f < doc.frame_count; ++f) {
    const double* row = doc.frame(f);
    for (int c = 0; c < doc.channel_count; ++c) {
      if (c) out += ' ';
      append_number(out, row[c]);
    }
    out += '\n';
  }
  return out;
}

void write_bvh_file(const BvhDocument& doc, const std::string& path) {
  check_plausible(doc, path == "-" ? "<stdout>" : path);
  write_file_atomic(path, write_bvh(doc));
}

}  // namespace strider::motion
