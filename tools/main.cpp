// pinpoint: one executable, one subcommand per job. Subcommands throw InputError for bad
// input; it is printed as "pinpoint: error: ..." with exit status 2, and so are the
// argument parser's errors (unknown options, missing or malformed values). Under an MPI
// launcher (run_processes.hpp) only eval and train run, split over the ranks; a rank that
// fails ends the others.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>
#include <exception>

#include "commands.hpp"
#include "run_context.hpp"
#include "run_processes.hpp"
#include "common/error.hpp"

namespace {
int run(int argc, char** argv) {
  pinpoint::set_invocation(argc, argv);
  const pinpoint::Processes& procs = pinpoint::processes();
  if (procs.size() > 1 && (argc < 2 || (std::strcmp(argv[1], "eval") != 0 && std::strcmp(argv[1], "train") != 0))) {
    std::fprintf(stderr, "pinpoint: error%s: %d processes were started, but only eval and train split their work over "
                 "MPI ranks; run '%s' as one process\n", pinpoint::rank_suffix(), procs.size(), argc > 1 ? argv[1] : "");
    return 2;
  }
  CLI::App app{"pinpoint: image-based learned guidance for lunar pinpoint landing"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Help for every subcommand");
  pinpoint::add_eval_command(app);
  pinpoint::add_sim_command(app);
  pinpoint::add_render_command(app);
  pinpoint::add_config_command(app);
  pinpoint::add_hil_command(app);
  pinpoint::add_weights_command(app);
  pinpoint::add_train_command(app);
  pinpoint::add_export_command(app);
  pinpoint::add_diagnose_command(app);
  pinpoint::add_optimal_command(app);
  pinpoint::add_nav_profile_command(app);
  pinpoint::add_sweep_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and friends exit 0; every other parser error (unknown or missing option, a
    // value of the wrong type) is bad input like any other: status 2, as documented.
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --help-all
    std::fprintf(stderr, "pinpoint: error%s: %s\nRun with --help for more information.\n", pinpoint::rank_suffix(),
                 e.what());
    return 2;
  } catch (const pinpoint::InputError& e) {
    std::fprintf(stderr, "pinpoint: error%s: %s\n", pinpoint::rank_suffix(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pinpoint: internal error%s: %s\n", pinpoint::rank_suffix(), e.what());
    return 3;
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  pinpoint::start_processes(&argc, &argv);
  const int rc = run(argc, argv);
  std::fflush(stderr);
  return pinpoint::end_processes(rc);
}
