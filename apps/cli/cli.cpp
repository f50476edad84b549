#include "cli.h"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include "strider/common/fileio.h"
#include "strider/common/parallel.h"
#include "strider/version.h"

namespace strider::cli {

namespace {
int verbosity = 0;

// Flushes stdout and reports a write error that happened at any time during the run (a full
// disk, /dev/full, a closed pipe without SIGPIPE): output that was lost is a failed run.
int check_stdout(int status) {
  errno = 0;
  std::cout.flush();
  const bool flushed = std::fflush(stdout) == 0;
  if (flushed && !std::ferror(stdout) && std::cout.good()) return status;
  const int err = errno != 0 ? errno : EIO;
  print_error(std::string("writing standard output: ") + std::strerror(err));
  return status == kOk ? kFailed : status;
}
// CLI11's message, with the subcommands named when one is missing or unknown.
std::string usage_message(CLI::App& app, const CLI::ParseError& e) {
  std::string message = e.what();
  const auto subcommands = app.get_subcommands([](CLI::App*) { return true; });
  if (subcommands.empty() || message.find("subcommand") == std::string::npos) return message;
  std::string names;
  for (std::size_t i = 0; i < subcommands.size(); ++i)
    names += (i == 0                        ? ""
              : i + 1 == subcommands.size() ? " or "
                                            : ", ") +
             subcommands[i]->get_name();
  message = "A subcommand is required: " + names;
  const auto extra = app.remaining();
  if (!extra.empty()) message += " ('" + extra.front() + "' is not one)";
  return message;
}

// The tool's example (add_common), for its manual page.
std::string example_text;
// The words a choice option accepts, for the completion (LayeredSettings::option notes them).
std::vector<std::pair<const CLI::Option*, std::vector<std::string>>> choice_words;

// Text for roff: backslashes and minus signs escaped, a line that starts with '.' or '\'' guarded.
std::string roff(const std::string& text) {
  std::string out;
  bool line_start = true;
  for (const char c : text) {
    if (line_start && (c == '.' || c == '\'')) out += "\\&";
    out += c == '\\' ? std::string("\\e") : c == '-' ? std::string("\\-") : std::string(1, c);
    line_start = c == '\n';
  }
  return out;
}

// `text` with share_dir() written as DATA: a manual page is generated in the build tree but
// read where the tool is installed.
std::string without_share(std::string text) {
  const std::string share = share_dir();
  for (auto at = text.find(share); at != std::string::npos; at = text.find(share, at))
    text.replace(at, share.size(), "DATA");
  return text;
}

// The options CLI11 shows in --help (a hidden option has no group), in declaration order.
std::vector<const CLI::Option*> shown_options(const CLI::App& app) {
  std::vector<const CLI::Option*> out;
  for (const CLI::Option* o : app.get_options())
    if (!o->get_group().empty()) out.push_back(o);
  return out;
}

// Whether the option takes a value: a flag has no type name (as --help shows it).
bool takes_value(const CLI::Option* o) {
  return o->get_type_size() != 0 && !o->get_type_name().empty();
}

// One option as a manual page's tagged paragraph: its names and value, its meaning and default.
std::string man_option(const CLI::Option* o) {
  std::string names = o->nonpositional() ? o->get_name(false, true) : o->get_name(true);
  for (auto at = names.find(','); at != std::string::npos; at = names.find(',', at + 2))
    names.replace(at, 1, ", ");
  std::string out = ".TP\n\\fB" + roff(names) + "\\fR";
  if (takes_value(o) && o->nonpositional()) out += " \\fI" + roff(o->get_type_name()) + "\\fR";
  out += "\n" + roff(without_share(o->get_description()));
  if (!o->get_default_str().empty())
    out += " (default: " + roff(without_share(o->get_default_str())) + ")";
  return out + "\n";
}

std::string man_page(const CLI::App& app) {
  const std::string name = app.get_name(), description = app.get_description();
  std::string upper = name;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  // The whatis line: the description up to its first colon or full stop.
  const std::string summary = description.substr(0, description.find_first_of(":."));
  std::string out = ".TH " + roff(upper) + " 1 \"\" \"strider " + std::string(kVersion) +
                    "\" \"strider manual\"\n.SH NAME\n" + roff(name) + " \\- " + roff(summary) +
                    "\n.SH SYNOPSIS\n.B " + roff(name) + "\n[\\fIOPTIONS\\fR]";
  const auto subcommands = app.get_subcommands([](const CLI::App*) { return true; });
  if (!subcommands.empty()) out += " \\fISUBCOMMAND\\fR";
  for (const CLI::Option* o : app.get_options())
    if (o->get_positional()) out += " \\fI" + roff(o->get_name(true)) + "\\fR";
  out += "\n.SH DESCRIPTION\n" + roff(description) + "\n.SH OPTIONS\n";
  for (const CLI::Option* o : shown_options(app)) out += man_option(o);
  if (!subcommands.empty()) {
    out += ".SH SUBCOMMANDS\n";
    for (const CLI::App* sub : subcommands) {
      out += ".SS " + roff(sub->get_name()) + "\n" + roff(sub->get_description()) + "\n";
      for (const CLI::Option* o : shown_options(*sub)) out += man_option(o);
    }
  }
  // The help footer indents the example's lines after the first; the page does not.
  std::string example = example_text;
  for (auto at = example.find("\n  "); at != std::string::npos; at = example.find("\n  ", at))
    example.erase(at + 1, 2);
  out += ".SH EXAMPLE\n.nf\n" + roff(example) + "\n.fi\n";
  out += ".SH FILES\n.TP\n.I DATA\nThe tool's data, \\fB" + roff(STRIDER_SHARE_RELATIVE) +
         "\\fR beside the executable (/usr/share/strider for the package): models/ (the default "
         "model), configs/ (the documented settings and the skeleton profiles), paths/ (path "
         "specs).\n.SH ENVIRONMENT\n.TP\n.B STRIDER_MODEL\nThe model used when \\-\\-model is not "
         "given.\n.TP\n.B STRIDER_CONFIGS\nThe folder of configs and skeleton profiles, instead of "
         "DATA/configs.\n.SH EXIT STATUS\n0 success, 1 bad data or a failed run, 2 bad usage.\n";
  return out;
}

// The file name patterns an option's value completes to, from the kinds its help names
// ("BVH", "JSON", "checkpoint", "PATH.png" ...); empty for a value that is not a file.
std::vector<std::string> file_kinds(const CLI::Option* o) {
  std::string text = o->get_name(true, true) + " " + o->get_description();
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto has = [&text](const char* word) { return text.find(word) != std::string::npos; };
  std::vector<std::string> kinds;
  if (has("bvh")) kinds.push_back("bvh");
  if (has("json") || has("config") || has("settings")) kinds.push_back("json");
  if (has("--model") || has("checkpoint")) kinds.push_back("ckpt");
  if (has("clip set") || has("--clips")) kinds.push_back("bin");
  for (const char* ext : {"csv", "png", "svg", "gif", "webp", "html"})
    if (has(ext)) kinds.push_back(ext);
  if (kinds.empty() && (has("director") || has("folder"))) kinds.push_back("/");
  return kinds;
}

// The bash code that completes an option's value into COMPREPLY, or "" when it is not known.
std::string complete_value(const CLI::App& app, const CLI::Option* o) {
  if (o->get_name() == "--style" && app.get_option_no_throw("--list-styles"))
    return "_strider_styles";
  for (const auto& [option, words] : choice_words)
    if (option == o) {
      std::string list;
      for (const auto& w : words) list += (list.empty() ? "" : " ") + w;
      return "COMPREPLY=($(compgen -W '" + list + "' -- \"$cur\"))";
    }
  // A CLI::IsMember check shows its words in the type name: TEXT:{m,cm,mm}.
  const std::string type = o->get_type_name();
  const auto open = type.find('{'), close = type.find('}');
  if (open != std::string::npos && close != std::string::npos && close > open) {
    std::string list = type.substr(open + 1, close - open - 1);
    for (char& c : list)
      if (c == ',') c = ' ';
    return "COMPREPLY=($(compgen -W '" + list + "' -- \"$cur\"))";
  }
  const auto kinds = file_kinds(o);
  if (kinds.empty()) return "";
  if (kinds.front() == "/") return "_filedir -d";
  std::string pattern;
  for (const auto& k : kinds) pattern += (pattern.empty() ? "" : "|") + k;
  return "_filedir '@(" + pattern + ")'";
}

std::string completion(const CLI::App& app) {
  std::string fn = "_strider_" + app.get_name();
  for (char& c : fn)
    if (c == '-') c = '_';
  std::vector<const CLI::App*> apps{&app};
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    apps.push_back(sub);
  std::string cases, names, subcommands, positional;
  for (const CLI::App* a : apps) {
    if (a != &app) subcommands += (subcommands.empty() ? "" : " ") + a->get_name();
    for (const CLI::Option* o : shown_options(*a)) {
      if (!o->nonpositional()) {
        if (positional.empty()) positional = complete_value(*a, o);
        continue;
      }
      std::string pattern;
      for (const auto& n : o->get_snames()) pattern += (pattern.empty() ? "-" : "|-") + n;
      for (const auto& n : o->get_lnames()) pattern += (pattern.empty() ? "--" : "|--") + n;
      names += " " + pattern;
      if (!takes_value(o)) continue;
      const std::string action = complete_value(*a, o);
      cases += "    " + pattern + ") " + (action.empty() ? "" : action + "; ") + "return ;;\n";
    }
  }
  for (char& c : names)
    if (c == '|') c = ' ';
  std::string out = "# bash completion for " + app.get_name() + " (strider " + kVersion +
                    "), written by `" + app.get_name() + " --completion`\n";
  if (!cases.empty() && cases.find("_strider_styles") != std::string::npos)
    out +=
        "_strider_styles() {\n  local model=() i\n  for ((i = 1; i < cword; i++)); do\n"
        "    [[ ${words[i]} == --model ]] && model=(--model \"${words[i + 1]}\")\n  done\n"
        "  COMPREPLY=($(compgen -W \"$(\"${words[0]}\" --list-styles \"${model[@]}\" "
        "2>/dev/null | cut -d' ' -f1)\" -- \"$cur\"))\n}\n";
  out += fn + "() {\n  local cur prev words cword\n  _init_completion || return\n" +
         "  case $prev in\n" + cases + "  esac\n" + "  if [[ $cur == -* ]]; then\n" +
         "    COMPREPLY=($(compgen -W '" + names.substr(1) + "' -- \"$cur\"))\n    return\n  fi\n";
  if (!subcommands.empty())
    out += "  ((cword == 1)) && COMPREPLY=($(compgen -W '" + subcommands + "' -- \"$cur\"))\n";
  out += "  " + (positional.empty() ? std::string("_filedir") : positional) + "\n}\n" +
         "complete -F " + fn + " " + app.get_name() + "\n";
  return out;
}
}  // namespace

void add_common(CLI::App& app, const std::string& example) {
  app.set_version_flag("--version", std::string(app.get_name()) + " (strider) " + kVersion);
  app.add_flag_function(
      "-v,--verbose", [](std::int64_t n) { verbosity += static_cast<int>(n); },
      "More log output on stderr (repeatable)");
  app.add_flag_function(
      "-q,--quiet", [](std::int64_t n) { verbosity -= static_cast<int>(n); },
      "Only errors on stderr");
  app.footer("Example:\n  " + example + "\nData: " + share_dir() +
             " (models/, configs/, paths/; STRIDER_MODEL and STRIDER_CONFIGS override)");
  example_text = example;
}

void note_choices(const CLI::Option* option, std::vector<std::string> words) {
  choice_words.emplace_back(option, std::move(words));
}

std::string share_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  // Without /proc (a chroot without it mounted) the current folder stands in for bin/.
  const auto bin = ec ? std::filesystem::current_path(ec) : exe.parent_path();
  return (bin / STRIDER_SHARE_RELATIVE).lexically_normal().string();
}

std::string config_dir() {
  const char* env = std::getenv("STRIDER_CONFIGS");
  return env && *env ? env : share_dir() + "/configs";
}

std::string default_model() {
  const char* env = std::getenv("STRIDER_MODEL");
  return env && *env ? env : share_dir() + "/models/bandai-locomotion.ckpt";
}

void write_report(const std::string& path, const nlohmann::ordered_json& report) {
  if (path == "-")
    std::printf("%s\n", json_text(report, 2).c_str());
  else if (!path.empty())
    write_file_atomic(path, json_text(report, 2) + "\n");
}

void print_error(const std::string& message) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  std::fflush(stderr);
}

CLI::Validator number_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        const auto v = settings::finite_number(text);
        if (!v) return "'" + text + "' is not a finite number";
        if (*v < lo || *v > hi)
          return text + " is not in [" + settings::format_number(lo) + ", " +
                 settings::format_number(hi) + "]";
        return "";
      },
      "NUMBER in [" + settings::format_number(lo) + ", " + settings::format_number(hi) + "]");
}

CLI::Validator unsigned_integer() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (text.empty() || ec != std::errc() || ptr != end)
          return "'" + text + "' is not an integer in [0, 18446744073709551615]";
        return "";
      },
      "INTEGER in [0, 18446744073709551615]");
}

int run(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  // The build writes each tool's manual page and completion with these, from the declarations
  // --help shows; they are not options, so that --help stays as it was.
  if (argc == 2 && std::strcmp(argv[1], "--man") == 0) {
    std::fputs(man_page(app).c_str(), stdout);
    return check_stdout(kOk);
  }
  if (argc == 2 && std::strcmp(argv[1], "--completion") == 0) {
    std::fputs(completion(app).c_str(), stdout);
    return check_stdout(kOk);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return check_stdout(app.exit(e));
  } catch (const CLI::CallForAllHelp& e) {
    return check_stdout(app.exit(e));
  } catch (const CLI::CallForVersion& e) {
    return check_stdout(app.exit(e));
  } catch (const CLI::Success&) {
    return check_stdout(kOk);  // what the option printed is the run (--describe-config)
  } catch (const CLI::ParseError& e) {
    print_error(usage_message(app, e) + " (see " + app.get_name() + " --help)");
    return kUsage;
  }
  auto logger = spdlog::stderr_logger_st("strider");
  logger->set_pattern("%n: %l: %v");
  spdlog::set_default_logger(logger);
  int status = kFailed;
  try {
    // Under an MPI launcher every rank runs this; rank 0 alone logs more than errors.
    parallel::start(&argc, &argv);
    spdlog::set_level(verbosity < 0 || parallel::rank() > 0 ? spdlog::level::err
                      : verbosity > 0                       ? spdlog::level::debug
                                                            : spdlog::level::info);
    status = body();
  } catch (const strider::UsageError& e) {
    print_error(e.what());
    status = kUsage;
  } catch (const std::exception& e) {
    print_error(e.what());
    status = kFailed;
  }
  status = check_stdout(status);
  // A failed run leaves nothing behind: not the output written before a later step (a report,
  // the stdout summary, an export) failed.
  if (status != kOk) remove_committed_outputs();
  // A failed rank ends the others, which may be waiting for it in a collective.
  if (status != kOk) parallel::abort_all(status);
  parallel::stop();
  return status;
}

}  // namespace strider::cli
