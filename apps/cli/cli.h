#pragma once
// What every tool shares: option parsing with CLI11, logging flags, and the mapping from
// outcomes to exit codes (0 success, 1 bad data or failed run, 2 bad usage).
#include <cstdio>
#include <functional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "strider/common/settings.h"

namespace strider::cli {

inline constexpr int kOk = 0, kFailed = 1, kUsage = 2;

// Adds --version and -v/-q to `app`, with `example` and the data folder (share_dir) as the help
// footer (and `example` in the manual page, run).
void add_common(CLI::App& app, const std::string& example);

// Notes the words a choice option accepts, for --completion.
void note_choices(const CLI::Option* option, std::vector<std::string> words);

// Parses argv into `app` and runs `body`. The command lines `TOOL --man` and `TOOL --completion`
// print the tool's manual page (roff) and its bash completion (option names; values completed by
// the file kinds their help names, the words of a choice, the model's styles for --style), made
// from `app`'s declarations, and return 0. Help and version print and return 0; a usage error
// prints "error: ..." and returns 2; an exception from `body` prints "error: what()" and
// returns 1. Otherwise returns what `body` returns. Standard output is flushed and checked at the
// end (a write error fails the run); a run that fails removes the files and directories it has
// committed (strider::committed_outputs, fileio.h).
int run(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

// The tools' own data (models/, configs/, paths/), found from the executable itself: the
// directory STRIDER_SHARE_RELATIVE ("../share/strider") beside /proc/self/exe's folder. An
// installed tool finds what `cmake --install` put in PREFIX/share/strider; a tool in a build
// tree finds the mirror the configure step makes there (links into the source tree), so no
// build-time absolute path is compiled in and a moved prefix keeps its data. The path is
// returned whether or not it exists (the file that is then missing is what the error names).
std::string share_dir();
// The directory of the documented defaults (prep.json, skeletons/ ...): the environment's
// STRIDER_CONFIGS if set, else share_dir()/configs.
std::string config_dir();
// The model the tools use when --model is not given: the environment's STRIDER_MODEL if set,
// else share_dir()/models/bandai-locomotion.ckpt.
std::string default_model();

// Writes a JSON report: to stdout for "-", else atomically to the file; nothing for "".
void write_report(const std::string& path, const nlohmann::ordered_json& report);

// Prints "error: message" on stderr.
void print_error(const std::string& message);

// A check for a numeric option: the whole text is a finite number in [lo, hi] (NaN and "1e999"
// are refused, and the message is short).
CLI::Validator number_in(double lo, double hi);

// A check for a seed or count option: the whole text is a decimal integer in [0, 2^64 - 1] ("-1",
// which CLI11 would wrap to 2^64 - 1, and "18446744073709551616" are refused).
CLI::Validator unsigned_integer();

// A CLI11 check that accepts what `parse` accepts and reports its message otherwise, so that a
// bad value is a usage error (exit code 2) with the library's own words.
template <class Parse>
CLI::Validator accepted_by(Parse parse) {
  return CLI::Validator(
      [parse](std::string& value) {
        try {
          parse(value);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      },
      "");
}

// Settings layered as a user expects: the built-in defaults (the options struct's initialisers,
// equal to configs/*.json), then --config FILE, then only the options typed on the command line,
// in the order typed. Each command-line option is declared from the schema's field (meaning and
// range), and its value is checked when the command line is parsed (a bad value is a usage
// error, exit 2). The object must outlive the parse (its options write into it).
template <class Options>
class LayeredSettings {
 public:
  // Adds --config (required when `config_required`), --print-config and --describe-config to
  // `app`. --describe-config prints the schema's reference (settings::describe) under the
  // heading "## TOOL: WHAT" while the command line is parsed, so that it needs no --config, and
  // ends the run with exit code 0.
  LayeredSettings(CLI::App& app, const settings::Schema<Options>& schema,
                  const std::string& config_help, bool config_required = false)
      : app_(app), schema_(schema) {
    auto* c = app.add_option("--config", config_, config_help);
    if (config_required) c->required();
    app.add_flag("--print-config", print_, "Print the settings in force as JSON and exit");
    app.add_flag_callback(
        "--describe-config",
        [&app, &schema] {
          std::printf("## %s: %s\n\n%s", app.get_name().c_str(), schema.what().c_str(),
                      schema.describe().c_str());
          throw CLI::Success();
        },
        "Print every setting (key, type, range, default, meaning) as Markdown and exit");
  }
  LayeredSettings(const LayeredSettings&) = delete;
  LayeredSettings& operator=(const LayeredSettings&) = delete;

  // Declares the option `name` ("--alpha") for the schema key `path` ("alpha",
  // "constraints.iterations"); `doc` replaces the schema's text when given.
  CLI::Option* option(const std::string& name, const std::string& path,
                      const std::string& doc = "") {
    const settings::FieldInfo* found = schema_.find(path);
    if (!found || found->kind == settings::Kind::group || found->kind == settings::Kind::flag)
      throw std::logic_error("no setting '" + path + "' for option " + name);
    const settings::FieldInfo info = *found;
    auto* o = app_.add_option_function<std::string>(
        name,
        [this, path, info, name](const std::string& text) {
          typed_.emplace_back(path, name, settings::value_from_text(info, name, text));
        },
        (doc.empty() ? info.doc : doc) + " (" + info.expected() + ")");
    o->check(CLI::Validator(
        [this, path, info, name](std::string& text) -> std::string {
          try {
            Options scratch{};
            schema_.read(scratch,
                         settings::patch_at(path, settings::value_from_text(info, name, text)),
                         name);
          } catch (const std::exception& e) {
            // CLI11 puts the option's name in front of the message itself.
            const std::string message = e.what(), prefix = name + ": ";
            return message.rfind(prefix, 0) == 0 ? message.substr(prefix.size()) : message;
          }
          return "";
        },
        ""));
    if (info.kind == settings::Kind::choice) note_choices(o, info.words);
    o->type_name(info.kind == settings::Kind::choice ? "WORD"
                 : info.kind == settings::Kind::text ? "TEXT"
                                                     : "NUMBER");
    o->default_str(default_text(path));
    return o;
  }

  // Declares the flag `name` that sets the boolean setting `path` to `value`.
  CLI::Option* flag(const std::string& name, const std::string& path, bool value,
                    const std::string& doc) {
    const settings::FieldInfo* info = schema_.find(path);
    if (!info || info->kind != settings::Kind::flag)
      throw std::logic_error("no flag setting '" + path + "' for option " + name);
    return app_.add_flag_callback(
        name, [this, path, name, value] { typed_.emplace_back(path, name, value); }, doc);
  }

  // The settings in force. Throws settings::SettingsError naming the config file, or the option,
  // for a bad key or value or a broken rule.
  Options resolve(Options defaults = {}) const {
    Options o = config_.empty() ? std::move(defaults) : schema_.load(config_, std::move(defaults));
    for (const auto& [path, name, value] : typed_)
      schema_.read(o, settings::patch_at(path, value), name);
    schema_.validate(o, config_.empty() ? "the command line" : config_ + " with the command line");
    return o;
  }

  // With --print-config: prints `o` as JSON on stdout and returns true (the tool then exits).
  bool print_config(const Options& o) const {
    if (print_) std::printf("%s\n", json_text(schema_.to_json(o), 2).c_str());
    return print_;
  }
  const std::string& config_path() const { return config_; }

 private:
  std::string default_text(const std::string& path) const {
    const auto j = schema_.value_at(Options{}, path);
    return j.is_string() ? j.template get<std::string>() : j.dump();
  }

  CLI::App& app_;
  const settings::Schema<Options>& schema_;
  std::string config_;
  bool print_ = false;
  std::vector<std::tuple<std::string, std::string, nlohmann::json>> typed_;  // path, option, value
};

}  // namespace strider::cli
