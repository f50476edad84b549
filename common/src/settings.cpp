#include "strider/common/settings.h"

#include <cstdlib>

namespace strider::settings {

std::optional<double> finite_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

nlohmann::json value_from_text(const FieldInfo& info, const std::string& name,
                               const std::string& text) {
  if (info.kind != Kind::number && info.kind != Kind::integer) return text;
  const auto v = finite_number(text);
  if (!v) throw SettingsError(name + ": '" + text + "' is not a finite number");
  if (info.kind == Kind::integer && std::floor(*v) == *v && std::abs(*v) < 9e15)
    return static_cast<std::int64_t>(*v);
  return *v;
}

namespace {

const char* type_of(Kind kind) {
  switch (kind) {
    case Kind::number:
      return "number";
    case Kind::integer:
      return "integer";
    case Kind::flag:
      return "boolean";
    case Kind::text:
      return "string";
    case Kind::choice:
      return "choice";
    case Kind::group:
      return "object";
    case Kind::list:
      return "array of objects";
  }
  return "";
}

std::string range_of(const FieldInfo& f) {
  switch (f.kind) {
    case Kind::number:
    case Kind::integer:
      return format_number(f.lo) + " to " + format_number(f.hi);
    case Kind::choice: {
      std::string s;
      for (const auto& w : f.words) s += (s.empty() ? "`" : ", `") + w + "`";
      return s;
    }
    default:
      return "";
  }
}

// A table cell: a '|' would end it, a newline the row.
std::string cell(const std::string& text) {
  std::string s;
  for (const char c : text) {
    if (c == '|') s += '\\';
    s += c == '\n' ? ' ' : c;
  }
  return s;
}

void rows(const std::vector<FieldInfo>& fields, const nlohmann::ordered_json& defaults,
          const std::string& prefix, std::string& out) {
  for (const auto& f : fields) {
    const std::string key = prefix + f.key;
    const auto& value = defaults.at(f.key);
    // An object's keys have their own rows; an element's defaults are its keys' defaults.
    const std::string shown = f.kind == Kind::group ? "" : "`" + cell(value.dump()) + "`";
    out += "| `" + key + "` | " + type_of(f.kind) + " | " + range_of(f) + " | " + shown + " | " +
           cell(f.doc) + " |\n";
    if (f.kind == Kind::group) rows(f.fields, value, key + ".", out);
    if (f.kind == Kind::list) rows(f.fields, f.element, key + "[].", out);
  }
}

}  // namespace

std::string describe(const std::vector<FieldInfo>& fields, const nlohmann::ordered_json& defaults) {
  std::string out =
      "| key | type | range or choices | default | meaning |\n| --- | --- | --- | --- | --- |\n";
  rows(fields, defaults, "", out);
  return out;
}

}  // namespace strider::settings
