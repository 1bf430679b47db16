// `pinpoint weights`: writes a generated weight header for the flight module, or the
// shipped weights as a blob file.
//   pinpoint weights --random --seed S --out flight/generated/<name>.hpp
//   pinpoint weights --shipped --blob FILE   (the compiled-in shipped float blob, for
//                                             `eval --weights FILE` once another ships)
// A thin command over ground/export (pinpoint_export): the seeded random set until the
// trainer exports trained weights through the same writer.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "bridge/flight_policy.hpp"
#include "generated/shipped_weights.hpp"
#include "common/error.hpp"
#include "common/output_files.hpp"
#include "weights_header.hpp"

namespace pinpoint {

void add_weights_command(CLI::App& app) {
  struct Options {
    bool random = false;
    bool shipped = false;
    std::uint64_t seed = 1;
    std::string out, blob;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("weights", "Write a flight weight header (float + quantised int16, hashed)");
  cmd->add_flag("--random", opt->random, "Seeded random weights (until trained weights exist)");
  cmd->add_option("--seed", opt->seed, "Seed of the random weight set")
      ->capture_default_str()
      ->check(non_negative_integer());
  cmd->add_option("--out", opt->out, "Output header, e.g. flight/generated/random_seed1.hpp");
  cmd->add_flag("--shipped", opt->shipped, "The shipped weights (flight/generated/shipped_weights.hpp)");
  cmd->add_option("--blob", opt->blob, "With --shipped: write its float weight blob (eval --weights FILE)");
  cmd->callback([opt]() {
    if (opt->shipped) {
      if (opt->random || opt->blob.empty() || !opt->out.empty()) {
        throw InputError("weights: --shipped takes --blob FILE only");
      }
      const std::filesystem::path parent = std::filesystem::path(opt->blob).parent_path();
      if (!parent.empty()) std::filesystem::create_directories(parent);
      write_file_atomic(opt->blob, weight_blob_bytes(flight::shipped::kWeightsF32));
      std::printf("weights: wrote %s (the float blob of %s, hash %016llx)\n", opt->blob.c_str(), flight::shipped::kName,
                  static_cast<unsigned long long>(flight::shipped::kWeightsF32.content_hash));
      return;
    }
    if (!opt->random || opt->out.empty()) {
      throw InputError("weights: give --random --seed S --out HEADER, or --shipped --blob FILE");
    }
    const auto blob = ground::weights_export::random_weights(opt->seed);
    const std::string provenance =
        "pinpoint weights --random --seed " + std::to_string(opt->seed) + " --out " + opt->out;
    try {
      ground::weights_export::write_weights_header(opt->out, *blob, provenance);
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
    std::printf("weights: wrote %s (namespace pinpoint::flight::generated::%s)\n", opt->out.c_str(),
                ground::weights_export::header_name_for(opt->out).c_str());
  });
}

}  // namespace pinpoint
