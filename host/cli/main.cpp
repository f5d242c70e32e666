// cortexfold command-line entry point.
// Global flags (accepted before or after the command, on every command): -q/--quiet,
// -v/--verbose, --version; the log level and colour rules are in host/core/log.hpp.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "cortexfold/version.hpp"
#include "host/cli/commands.hpp"
#include "host/core/allocator.hpp"
#include "host/core/error.hpp"
#include "host/core/log.hpp"

namespace {

/// Levenshtein distance (insert, delete, substitute: cost 1 each).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// The closest of `names` to `word` when it is near enough to be a typo (at most a third of
/// the word's length, and at least 1, edits away); "" otherwise.
std::string closest(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(1, word.size() / 3) + 1;
  for (const std::string& n : names) {
    const std::size_t d = edit_distance(word, n);
    if (d < best_d) {
      best_d = d;
      best = n;
    }
  }
  return best;
}

std::vector<std::string> subcommand_names(const CLI::App& app) {
  std::vector<std::string> out;
  for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) out.push_back(s->get_name());
  return out;
}

/// Every long and short option name of `app` and of its parents (global flags fall through).
std::vector<std::string> option_names(const CLI::App* app) {
  std::vector<std::string> out;
  for (; app != nullptr; app = app->get_parent())
    for (const CLI::Option* o : app->get_options()) {
      for (const std::string& l : o->get_lnames()) out.push_back("--" + l);
      for (const std::string& s : o->get_snames()) out.push_back("-" + s);
    }
  return out;
}

/// "cortexfold mesh ellipsoid" for the deepest command that was parsed.
const CLI::App* deepest_parsed(const CLI::App& app, std::string& path) {
  const CLI::App* cur = &app;
  path = "cortexfold";
  for (;;) {
    const auto subs = cur->get_subcommands();
    if (subs.empty()) return cur;
    cur = subs.front();
    path += " " + cur->get_name();
  }
}

/// An unknown word where a command is expected ("cortexfold simulat"): checked before CLI11
/// parses, which would only say that a subcommand is required. Returns the exit code, or -1
/// when argv names a command (or asks for help/version).
int check_command_word(const CLI::App& app, int argc, char** argv) {
  const std::vector<std::string> names = subcommand_names(app);
  for (int i = 1; i < argc; ++i) {
    const std::string w = argv[i];
    if (w == "--") break;
    if (!w.empty() && w[0] == '-') {
      if (w == "-h" || w == "--help" || w == "--version") return -1;
      // A global option; one that takes a value ("--progress-interval 5") skips it too.
      const CLI::Option* o = w.find('=') == std::string::npos ? app.get_option_no_throw(w) : nullptr;
      if (o != nullptr && o->get_items_expected_min() > 0) ++i;
      continue;  // CLI11 checks the option
    }
    if (std::find(names.begin(), names.end(), w) != names.end()) return -1;
    const std::string near = closest(w, names);
    std::cerr << "cortexfold: error: unknown command '" << w << "'";
    if (!near.empty()) std::cerr << "; did you mean '" << near << "'?";
    std::cerr << "\n  commands: ";
    for (std::size_t k = 0; k < names.size(); ++k) std::cerr << (k ? ", " : "") << names[k];
    std::cerr << " (cortexfold --help)\n";
    return 2;
  }
  std::cerr << "cortexfold: error: no command given; one of: ";
  for (std::size_t k = 0; k < names.size(); ++k) std::cerr << (k ? ", " : "") << names[k];
  std::cerr << " (cortexfold --help)\n";
  return 2;
}

/// Arguments no command took: name each, with the closest option of the command when one is
/// near, and the command's --help.
int report_extras(const CLI::App& app) {
  std::string path;
  const CLI::App* cmd = deepest_parsed(app, path);
  const std::vector<std::string> opts = option_names(cmd);
  const std::vector<std::string> subs = subcommand_names(*cmd);
  bool after_unknown_option = false;
  for (const std::string& w : app.remaining(true)) {
    // A word right after an unknown option is taken as its value, not reported again.
    if (after_unknown_option && (w.empty() || w[0] != '-')) {
      after_unknown_option = false;
      continue;
    }
    after_unknown_option = !w.empty() && w[0] == '-' && w.find('=') == std::string::npos;
    if (!w.empty() && w[0] == '-') {
      const std::string key = w.substr(0, w.find('='));
      const std::string near = closest(key, opts);
      std::cerr << "cortexfold: error: unknown option '" << key << "' for '" << path << "'";
      if (!near.empty()) std::cerr << "; did you mean '" << near << "'?";
      std::cerr << "\n";
    } else {
      const std::string near = subs.empty() ? std::string() : closest(w, subs);
      std::cerr << "cortexfold: error: unexpected argument '" << w << "' for '" << path << "'";
      if (!near.empty()) std::cerr << "; did you mean '" << near << "'?";
      std::cerr << "\n";
    }
  }
  std::cerr << "Run with --help for more information (" << path << " --help).\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  cf::tune_allocator_for_large_arrays();
  CLI::App app{
      "cortexfold: simulate cortical folding (Tallinen differential growth) and measure "
      "how folds depend on the brain's initial shape"};
  app.set_version_flag("--version", std::string(cf::kVersion) + " (" + cf::kGitHash + ")");
  app.require_subcommand(1);
  // Options a command does not know fall through to the app: the global flags below work
  // before and after the command (`cortexfold -q simulate ...`, `cortexfold simulate ... -q`).
  app.fallthrough(true);
  bool quiet = false, verbose = false;
  app.add_flag("-q,--quiet", quiet, "errors only: no info, warning or progress lines");
  app.add_flag("-v,--verbose", verbose,
               "debug lines too (e.g. gmsh's log); default level: $CORTEXFOLD_LOG_LEVEL "
               "(error, warning, info, debug), else info");
  double progress_interval = cf::log::kDefaultProgressInterval;
  app.add_option("--progress-interval", progress_interval,
                 "seconds between progress lines when stderr is not a terminal (a file, a Slurm log)")
      ->capture_default_str();
  // Before any command's callback: the level every command logs at.
  app.parse_complete_callback([&] {
    cf::log::init(cf::log::resolve_level(quiet, verbose));
    cf::log::set_progress_interval(progress_interval);
  });
  cf::cli::register_info(app);
  cf::cli::register_mesh(app);
  cf::cli::register_simulate(app);
  cf::cli::register_analyze(app);
  cf::cli::register_compare(app);
  cf::cli::register_study(app);
  cf::cli::register_plot(app);
  cf::cli::register_export(app);
  if (const int rc = check_command_word(app, argc, argv); rc >= 0) return rc;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ExtrasError&) {
    return report_extras(app);
  } catch (const CLI::RequiredError& e) {
    // A misspelt required option ("--sise") shows as both: name the misspelling first.
    if (!app.remaining(true).empty()) return report_extras(app);
    app.exit(e);
    return 2;
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message and usage hint
    return 2;
  } catch (const cf::UsageError& e) {
    std::cerr << "cortexfold: error: " << e.what() << "\n";
    return 2;
  } catch (const cf::Error& e) {
    std::cerr << "cortexfold: error: " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::bad_alloc&) {
    std::cerr << "cortexfold: error: out of memory; use a smaller mesh or a larger machine\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "cortexfold: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
