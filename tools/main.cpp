// pinpoint: one executable, one subcommand per job. Subcommands throw InputError for bad
// input; it is printed as "pinpoint: error: ..." with exit status 2, and so are the
// argument parser's errors (unknown options, missing or malformed values). Under an MPI
// launcher (run_processes.hpp) only eval and train run, split over the ranks; a rank that
// fails ends the others.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "commands.hpp"
#include "run_context.hpp"
#include "run_processes.hpp"
#include "common/error.hpp"

namespace {
// Every rank of one run must be started with the same arguments: rank 0 labels and
// writes the results, so a rank with another seed or configuration would mix its
// episodes in unseen. The first argument that differs, or "" when all agree.
std::string argument_mismatch(pinpoint::Processes& procs, int argc, char** argv) {
  std::string mine;
  for (int i = 1; i < argc; ++i) mine.append(argv[i]).push_back('\0');
  const std::vector<std::string> all = procs.all_gather(mine);
  for (std::size_t r = 1; r < all.size(); ++r) {
    if (all[r] == all[0]) continue;
    auto split = [](const std::string& s) {
      std::vector<std::string> v;
      for (std::size_t a = 0, b; a < s.size(); a = b + 1) v.push_back(s.substr(a, (b = s.find('\0', a)) - a));
      return v;
    };
    const std::vector<std::string> a = split(all[0]), b = split(all[r]);
    std::size_t k = 0;
    while (k < a.size() && k < b.size() && a[k] == b[k]) ++k;
    auto arg = [](const std::vector<std::string>& v, std::size_t i) {
      return i < v.size() ? "'" + v[i] + "'" : std::string("(none)");
    };
    return "rank " + std::to_string(r) + " was started with other arguments than rank 0 (argument " +
           std::to_string(k + 1) + ": " + arg(b, k) + " against " + arg(a, k) +
           "); start every rank with the same command";
  }
  return "";
}

int run(int argc, char** argv) {
  pinpoint::set_invocation(argc, argv);
  pinpoint::Processes& procs = pinpoint::processes();
  if (procs.size() > 1 && (argc < 2 || (std::strcmp(argv[1], "eval") != 0 && std::strcmp(argv[1], "train") != 0))) {
    std::fprintf(stderr,
                 "pinpoint: error%s: %d processes were started, but only eval and train split their work over "
                 "MPI ranks; run '%s' as one process\n",
                 pinpoint::rank_suffix(), procs.size(), argc > 1 ? argv[1] : "");
    return 2;
  }
  if (procs.size() > 1) {
    const std::string why = argument_mismatch(procs, argc, argv);
    if (!why.empty()) {
      if (procs.rank() == 0) std::fprintf(stderr, "pinpoint: error: %s\n", why.c_str());  // every rank knows; one says
      return 2;
    }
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
  pinpoint::add_map_command(app);
  pinpoint::add_train_command(app);
  pinpoint::add_export_command(app);
  pinpoint::add_import_command(app);
  pinpoint::add_diagnose_command(app);
  pinpoint::add_readout_command(app);
  pinpoint::add_average_command(app);
  pinpoint::add_select_command(app);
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
