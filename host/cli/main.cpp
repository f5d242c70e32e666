// cortexfold command-line entry point.
#include <cstdio>
#include <exception>
#include <iostream>

#include "cortexfold/version.hpp"
#include "host/cli/commands.hpp"
#include "host/core/allocator.hpp"
#include "host/core/error.hpp"

int main(int argc, char** argv) {
  cf::tune_allocator_for_large_arrays();
  CLI::App app{
      "cortexfold: simulate cortical folding (Tallinen differential growth) and measure "
      "how folds depend on the brain's initial shape"};
  app.set_version_flag("--version", std::string(cf::kVersion) + " (" + cf::kGitHash + ")");
  app.require_subcommand(1);
  app.fallthrough(false);
  cf::cli::register_info(app);
  cf::cli::register_mesh(app);
  cf::cli::register_simulate(app);
  cf::cli::register_analyze(app);
  cf::cli::register_compare(app);
  cf::cli::register_study(app);
  cf::cli::register_plot(app);
  cf::cli::register_export(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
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
