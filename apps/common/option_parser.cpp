// SPDX-License-Identifier: BSD-3-Clause
#include "option_parser.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>

#include "config_file.hpp"
#include "help_layout.hpp"

namespace fingersmc::cli {
namespace {

/// CLI11's message as one line: "--dt: 1 required S missing" reads better
/// as "--dt: missing value", "no-fault was given a disallowed flag
/// override" as "--no-fault: takes no value".
std::string parseErrorLine(const CLI::ParseError& e) {
  std::string msg = e.what();
  for (char& c : msg) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  const std::string override_text = " was given a disallowed flag override";
  const auto over = msg.find(override_text);
  if (over != std::string::npos) msg = "--" + msg.substr(0, over) + ": takes no value";
  const auto colon = msg.find(": ");
  if (msg.rfind("--", 0) == 0 && colon != std::string::npos && msg.size() > 8 &&
      msg.compare(msg.size() - 8, 8, " missing") == 0) {
    msg = msg.substr(0, colon) + ": missing value";
  }
  return msg + " (see --help)";
}

/// CLI11 2.1 reads "--dt=" as "--dt" and takes the next argument as its
/// value ("--dt= --out x" would set dt to "--out"): refused first.
void refuseEmptyEquals(int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") break;
    if (a.rfind("--", 0) == 0 && a.size() > 3 && a.back() == '=' && a.find('=') == a.size() - 1) {
      throw UsageError(a.substr(0, a.size() - 1) + ": missing value after '='");
    }
  }
}

CLI::Option* addValue(CLI::App& app, const std::string& flag, std::vector<std::string>& into,
                      const std::string& metavar) {
  return app.add_option(flag, into)
      ->type_name(metavar)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->allow_extra_args(false);
}

void readConfig(const std::vector<OptionInfo>& options, const std::vector<std::string>& paths,
                CommandLine& out) {
  const std::string& path = paths.front();
  if (path.empty()) fail(Source{"", 0, "config"}, "expected a file name (got an empty value)");
  out.config_path = path;
  ConfigKeys keys;
  keys.known = [&options](const std::string& key) {
    return std::any_of(options.begin(), options.end(), [&key](const OptionInfo& o) { return o.key == key; });
  };
  keys.is_path = [&options](const std::string& key) {
    return std::any_of(options.begin(), options.end(),
                       [&key](const OptionInfo& o) { return o.key == key && o.is_path; });
  };
  out.from_file = readConfigFile(path, keys);
}

}  // namespace

ParseOutcome readCommandLine(const ProgramText& program, const std::vector<OptionInfo>& options, int argc,
                             const char* const* argv, CommandLine& out) {
  CLI::App app{program.description, program.name};
  app.set_version_flag("--version", program.name + " " + program.version);
  // Every value is read as text and converted by its option, so that each
  // bad value gets its message; a repeated flag is found by its count.
  std::map<std::string, std::vector<std::string>> values;
  std::map<std::string, CLI::Option*> flags;
  std::vector<std::string> config_paths;
  std::vector<std::string> list_format;
  CLI::Option* config = program.has_config ? addValue(app, "--config", config_paths, "FILE") : nullptr;
  addValue(app, "--list-keys", list_format, "FORMAT")->group("");
  for (const OptionInfo& o : options) {
    const std::string flag = "--" + o.key;
    flags[o.key] = o.isSwitch() ? app.add_flag(flag)->disable_flag_override()
                                : addValue(app, flag, values[o.key], o.metavar);
  }
  refuseEmptyEquals(argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << helpText(program, options, helpWidth());
    return ParseOutcome::exit_success;
  } catch (const CLI::CallForVersion&) {
    std::cout << program.name << " " << program.version << "\n";
    return ParseOutcome::exit_success;
  } catch (const CLI::ParseError& e) {
    throw UsageError(parseErrorLine(e));
  }
  if (!list_format.empty()) {
    std::cout << listKeys(program, options, list_format.back());
    return ParseOutcome::exit_success;
  }
  if (config != nullptr && config->count() > 1) fail(Source{"", 0, "config"}, "given more than once");
  for (const OptionInfo& o : options) {
    const CLI::Option* f = flags[o.key];
    if (f->count() > 1) fail(Source{"", 0, o.key}, "given more than once");
    if (f->count() == 1) {
      out.given[o.key] = RawValue{o.isSwitch() ? "true" : values[o.key].front(), Source{"", 0, o.key}};
    }
  }
  if (config != nullptr && config->count() == 1) readConfig(options, config_paths, out);
  return ParseOutcome::run;
}

void checkApplies(const std::vector<OptionInfo>& options, const std::map<std::string, RawValue>& values,
                  const std::string& controller, const std::string& integrator) {
  auto names = [](const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& n : v) s += (s.empty() ? "" : " and ") + n;
    return s;
  };
  auto has = [](const std::vector<std::string>& v, const std::string& n) {
    return v.empty() || std::find(v.begin(), v.end(), n) != v.end();
  };
  for (const OptionInfo& o : options) {
    const auto it = values.find(o.key);
    if (it == values.end()) continue;
    if (!has(o.integrators, integrator)) {
      fail(it->second.source,
           "does not apply to --integrator " + integrator + " (only to " + names(o.integrators) + ")");
    }
    if (!has(o.controllers, controller)) {
      fail(it->second.source,
           "does not apply to --controller " + controller + " (only to " + names(o.controllers) + ")");
    }
  }
}

std::string flagOfField(const std::vector<OptionInfo>& options, const std::string& field) {
  for (const OptionInfo& o : options) {
    for (const std::string& prefix : o.fields) {
      if (field.rfind(prefix, 0) == 0) return "--" + o.key;
    }
  }
  return "";
}

}  // namespace fingersmc::cli
