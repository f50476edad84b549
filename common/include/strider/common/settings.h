#pragma once
// One declaration per setting. A Schema<Options> is the table of an options struct: each key's
// name, type, range and meaning, declared once; its default is the struct's own initialiser.
// From the table come the JSON loader (strict: no silent coercion), the JSON writer, the
// validation, and the command-line options (apps/cli/cli.h), so the five of them cannot drift
// apart.
//
// Reading is a merge: keys absent from the JSON keep their value, so a file (or one typed
// option, given as a one-key object) is applied on top of whatever came before.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/common/fileio.h"

namespace strider::settings {

// A bad setting: an unknown key, a wrong type, a value out of range. what() names the source
// (a file or an option) and the key.
class SettingsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Kind { number, integer, flag, text, choice, group, list };

// "1e+06"-style text of a bound, short enough for a message.
inline std::string format_number(double v) {
  // The bound of a 64-bit seed: 2^64 - 1, which a double holds as 2^64.
  if (v == std::ldexp(1.0, 64)) return "18446744073709551615";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// What the command line needs to know about a field (apps/cli/cli.h), without its Options type.
struct FieldInfo {
  std::string key, doc;
  Kind kind = Kind::number;
  double lo = 0, hi = 0;                                     // number and integer
  std::vector<std::string> words;                            // choice
  std::function<const FieldInfo*(const std::string&)> find;  // group: a sub-key by path
  std::vector<FieldInfo> fields;   // group and list: the keys of the object or of an element
  nlohmann::ordered_json element;  // list: an element's defaults
  // "a number in [0, 1e+06]", "one of seed, holden", ...
  std::string expected() const {
    switch (kind) {
      case Kind::number:
        return "a number in [" + format_number(lo) + ", " + format_number(hi) + "]";
      case Kind::integer:
        return "an integer in [" + format_number(lo) + ", " + format_number(hi) + "]";
      case Kind::flag:
        return "true or false";
      case Kind::text:
        return "a string";
      case Kind::choice: {
        std::string s = "one of";
        for (std::size_t i = 0; i < words.size(); ++i) s += (i ? ", " : " ") + words[i];
        return s;
      }
      case Kind::group:
        return "an object";
      case Kind::list:
        return "an array of objects";
    }
    return "";
  }
};

// The whole text as a finite number ("1e999", "nan", "12abc" and "" are not), else nothing.
std::optional<double> finite_number(const std::string& text);

// The JSON value of a command-line option's text for a setting of `info`'s kind ("100" -> 100
// for a number, the text itself for a string or a choice). Throws SettingsError naming `name`
// for text that is not a finite number where one is expected.
nlohmann::json value_from_text(const FieldInfo& info, const std::string& name,
                               const std::string& text);

// The reference of a schema's keys as a Markdown table, one row per key (a group's and a list
// element's keys dotted below their own: "constraints.iterations", "more_labels[].style_group"):
// the key, its type, its range or choices, its default as JSON (`defaults`, the schema's
// to_json of the defaults) and its meaning (FieldInfo.doc). Ends with a newline.
std::string describe(const std::vector<FieldInfo>& fields, const nlohmann::ordered_json& defaults);

template <class Options>
class Schema {
 public:
  // `what` names the settings in messages ("the repair config").
  explicit Schema(std::string what) : what_(std::move(what)) {}

  // A floating-point setting in [lo, hi] (finite). `get` is a member pointer or a callable
  // Options& -> double& (for a setting inside a member struct).
  template <class Get>
  Schema& number(std::string key, Get get, double lo, double hi, std::string doc) {
    FieldInfo info{key, std::move(doc), Kind::number, lo, hi, {}, {}, {}, {}};
    return add(
        info,
        [=](Options& o, const nlohmann::json& v, const std::string& where) {
          if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < lo ||
              v.get<double>() > hi)
            throw SettingsError(where + ": " + key + " must be " + info.expected() + ", got " +
                                json_excerpt(v));
          std::invoke(get, o) = v.get<double>();
        },
        [=](const Options& o) { return nlohmann::ordered_json(std::invoke(get, o)); });
  }

  // An integer setting in [lo, hi]; a JSON number with a fraction (1.9) or a boolean is refused.
  template <class Get>
  Schema& integer(std::string key, Get get, double lo, double hi, std::string doc) {
    FieldInfo info{key, std::move(doc), Kind::integer, lo, hi, {}, {}, {}, {}};
    return add(
        info,
        [=](Options& o, const nlohmann::json& v, const std::string& where) {
          using T = std::remove_reference_t<decltype(std::invoke(get, o))>;
          const bool integral =
              v.is_number_integer() || (v.is_number_float() && std::isfinite(v.get<double>()) &&
                                        std::floor(v.get<double>()) == v.get<double>());
          const double d = v.is_number() ? v.get<double>() : 0;
          // A JSON number past the 64-bit integers is read as a double; 2^64 passes a bound of
          // 2^64 - 1 (which rounds to 2^64 as a double) but does not fit the field.
          bool fits = true;
          if constexpr (std::is_integral_v<T>)
            fits = !v.is_number_float() || d < std::ldexp(1.0, std::numeric_limits<T>::digits);
          if (!integral || !fits || d < lo || d > hi)
            throw SettingsError(where + ": " + key + " must be " + info.expected() + ", got " +
                                json_excerpt(v));
          if (v.is_number_unsigned())
            std::invoke(get, o) = T(v.get<std::uint64_t>());
          else if (v.is_number_integer())
            std::invoke(get, o) = T(v.get<std::int64_t>());
          else
            std::invoke(get, o) = T(d);
        },
        [=](const Options& o) { return nlohmann::ordered_json(std::invoke(get, o)); });
  }

  template <class Get>
  Schema& flag(std::string key, Get get, std::string doc) {
    FieldInfo info{key, std::move(doc), Kind::flag, 0, 0, {}, {}, {}, {}};
    return add(
        info,
        [=](Options& o, const nlohmann::json& v, const std::string& where) {
          if (!v.is_boolean())
            throw SettingsError(where + ": " + key + " must be true or false, got " +
                                json_excerpt(v));
          std::invoke(get, o) = v.get<bool>();
        },
        [=](const Options& o) { return nlohmann::ordered_json(bool(std::invoke(get, o))); });
  }

  template <class Get>
  Schema& text(std::string key, Get get, std::string doc) {
    FieldInfo info{key, std::move(doc), Kind::text, 0, 0, {}, {}, {}, {}};
    return add(
        info,
        [=](Options& o, const nlohmann::json& v, const std::string& where) {
          if (!v.is_string())
            throw SettingsError(where + ": " + key + " must be a string, got " + json_excerpt(v));
          std::invoke(get, o) = v.get<std::string>();
        },
        [=](const Options& o) { return nlohmann::ordered_json(std::invoke(get, o)); });
  }

  // A closed set: an enum spelt by `words` in JSON and on the command line.
  template <class Get, class E = std::remove_reference_t<std::invoke_result_t<Get, Options&>>>
  Schema& choice(std::string key, Get get,
                 std::vector<std::pair<std::string, std::type_identity_t<E>>> words,
                 std::string doc) {
    FieldInfo info{key, std::move(doc), Kind::choice, 0, 0, {}, {}, {}, {}};
    for (const auto& w : words) info.words.push_back(w.first);
    return add(
        info,
        [=](Options& o, const nlohmann::json& v, const std::string& where) {
          if (v.is_string())
            for (const auto& [word, value] : words)
              if (word == v.get<std::string>()) {
                std::invoke(get, o) = value;
                return;
              }
          throw SettingsError(where + ": " + key + " must be " + info.expected() + ", got " +
                              json_excerpt(v));
        },
        [=](const Options& o) {
          for (const auto& [word, value] : words)
            if (value == std::invoke(get, o)) return nlohmann::ordered_json(word);
          return nlohmann::ordered_json(nullptr);
        });
  }

  // A member struct written as a nested object under `key`.
  template <class Get, class Sub>
  Schema& group(std::string key, Get get, const Schema<Sub>& sub, std::string doc = "") {
    FieldInfo info{key, std::move(doc), Kind::group, 0, 0, {}, {}, {}, {}};
    info.find = [sub](const std::string& path) { return sub.find(path); };
    info.fields = sub.fields();
    return add(
        info,
        [=](Options& o, const nlohmann::json& v, const std::string& where) {
          if (!v.is_object())
            throw SettingsError(where + ": " + key + " must be a JSON object, got " +
                                json_excerpt(v));
          sub.read(std::invoke(get, o), v, where, key + ".");
        },
        [=](const Options& o) { return sub.to_json(std::invoke(get, o)); });
  }

  // A std::vector of structs written as a JSON array of objects under `key`. Each element is
  // read from Sub's defaults (so an element names only what differs) and checked by `sub`'s
  // rules; the array replaces the whole list. Not offered on the command line.
  template <class Get, class Sub>
  Schema& list(std::string key, Get get, const Schema<Sub>& sub, std::string doc = "") {
    FieldInfo info{key, std::move(doc), Kind::list, 0, 0, {}, {}, {}, {}};
    info.fields = sub.fields();
    info.element = sub.to_json(Sub{});
    return add(
        info,
        [=](Options& o, const nlohmann::json& v, const std::string& where) {
          if (!v.is_array())
            throw SettingsError(where + ": " + key + " must be an array of objects, got " +
                                json_excerpt(v));
          std::vector<Sub> items;
          for (std::size_t i = 0; i < v.size(); ++i) {
            const std::string at = key + "[" + std::to_string(i) + "]";
            if (!v[i].is_object())
              throw SettingsError(where + ": " + at + " must be a JSON object, got " +
                                  json_excerpt(v[i]));
            Sub item{};
            sub.read(item, v[i], where, at + ".");
            sub.validate(item, where + ": " + at);
            items.push_back(std::move(item));
          }
          std::invoke(get, o) = std::move(items);
        },
        [=](const Options& o) {
          nlohmann::ordered_json a = nlohmann::ordered_json::array();
          for (const auto& item : std::invoke(get, o)) a.push_back(sub.to_json(item));
          return a;
        });
  }

  // A member struct whose keys sit at this level (one flat file for both).
  template <class Get, class Sub>
  Schema& merge(Get get, const Schema<Sub>& sub) {
    for (const auto& f : sub.fields_) {
      Field g;
      g.info = f.info;
      g.read = [get, f](Options& o, const nlohmann::json& v, const std::string& where) {
        f.read(std::invoke(get, o), v, where);
      };
      g.write = [get, f](const Options& o) { return f.write(std::invoke(get, o)); };
      fields_.push_back(std::move(g));
    }
    for (const auto& r : sub.rules_)
      rules_.push_back(
          [get, r](const Options& o, const std::string& where) { r(std::invoke(get, o), where); });
    return *this;
  }

  // A check across fields (run by validate): throws SettingsError naming `where`.
  Schema& rule(std::function<void(const Options&, const std::string& where)> check) {
    rules_.push_back(std::move(check));
    return *this;
  }

  // Merges the keys of the JSON object `j` into `o`. "comment" and keys starting with '_' are
  // notes and skipped. Throws SettingsError naming `where` for an unknown key (listing the
  // known ones), a wrong type or a value out of range. Does not run the rules (validate).
  void read(Options& o, const nlohmann::json& j, const std::string& where,
            const std::string& prefix = "") const {
    if (!j.is_object()) throw SettingsError(where + ": " + what_ + " must be a JSON object");
    for (const auto& [key, v] : j.items()) {
      if (key == "comment" || key.rfind('_', 0) == 0) continue;
      const Field* f = field(key);
      if (!f) {
        std::string known;
        for (const auto& g : fields_) known += (known.empty() ? "" : ", ") + g.info.key;
        throw SettingsError(where + ": unknown key '" + prefix + key + "' in " + what_ + " (" +
                            known + ")");
      }
      f->read(o, v, where);
    }
  }

  // Runs every rule.
  void validate(const Options& o, const std::string& where) const {
    for (const auto& r : rules_) r(o, where);
  }

  // `defaults` with the file's keys merged in, validated. The file is read with
  // read_json_object (bounded, an error names the path).
  Options load(const std::string& path, Options defaults = {}) const {
    const nlohmann::json j = read_json_object(path, what_);
    read(defaults, j, path);
    validate(defaults, path);
    return defaults;
  }

  // Every key, in declaration order: what load reads back to the same options.
  nlohmann::ordered_json to_json(const Options& o) const {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const auto& f : fields_) j[f.info.key] = f.write(o);
    return j;
  }

  // The field at `path` ("alpha", "constraints.iterations", "weights.foot"), or nullptr.
  const FieldInfo* find(const std::string& path) const {
    const auto dot = path.find('.');
    const Field* f = field(path.substr(0, dot));
    if (!f) return nullptr;
    if (dot == std::string::npos) return &f->info;
    return f->info.find ? f->info.find(path.substr(dot + 1)) : nullptr;
  }

  const std::string& what() const { return what_; }

  // Every key's FieldInfo, in declaration order.
  std::vector<FieldInfo> fields() const {
    std::vector<FieldInfo> infos;
    for (const auto& f : fields_) infos.push_back(f.info);
    return infos;
  }

  // The value of the setting at `path` ("alpha", "constraints.iterations") in `o`, as to_json
  // writes it. Throws std::logic_error for a path that is not a key.
  nlohmann::ordered_json value_at(const Options& o, const std::string& path) const {
    nlohmann::ordered_json j = to_json(o);
    for (std::size_t start = 0;;) {
      const auto dot = path.find('.', start);
      const auto key = path.substr(start, dot == std::string::npos ? dot : dot - start);
      if (!j.is_object() || !j.contains(key))
        throw std::logic_error("no setting '" + path + "' in " + what_);
      j = nlohmann::ordered_json(j.at(key));
      if (dot == std::string::npos) return j;
      start = dot + 1;
    }
  }

  // The Markdown reference of the keys with the defaults of Options{} (settings::describe).
  std::string describe() const { return settings::describe(fields(), to_json(Options{})); }

 private:
  template <class R>
  friend class Schema;
  struct Field {
    FieldInfo info;
    std::function<void(Options&, const nlohmann::json&, const std::string&)> read;
    std::function<nlohmann::ordered_json(const Options&)> write;
  };
  template <class Read, class Write>
  Schema& add(FieldInfo info, Read read, Write write) {
    if (field(info.key)) throw std::logic_error("settings key '" + info.key + "' declared twice");
    fields_.push_back({std::move(info), std::move(read), std::move(write)});
    return *this;
  }
  const Field* field(const std::string& key) const {
    for (const auto& f : fields_)
      if (f.info.key == key) return &f;
    return nullptr;
  }
  std::string what_;
  std::vector<Field> fields_;
  std::vector<std::function<void(const Options&, const std::string&)>> rules_;
};

// A JSON object with `path`'s value set at its dotted key: {"constraints": {"iterations": v}}.
inline nlohmann::json patch_at(const std::string& path, nlohmann::json value) {
  const auto dot = path.find('.');
  if (dot == std::string::npos) return nlohmann::json{{path, std::move(value)}};
  return nlohmann::json{{path.substr(0, dot), patch_at(path.substr(dot + 1), std::move(value))}};
}

}  // namespace strider::settings
