#include "app/checkpoint_selection.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "app/guidance_setup.hpp"
#include "common/error.hpp"
#include "common/file.hpp"
#include "ground/train/candidates.hpp"
#include "ground/train/trainer.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

namespace pinpoint {
namespace fs = std::filesystem;

std::vector<std::string> run_candidates(const std::string& dir) {
  std::vector<std::string> files;
  for (const std::int64_t u : train::candidate_updates(dir))
    files.push_back((fs::path(dir) / train::candidate_name(u)).string());
  // best.bin is a copy of one candidate when the run kept candidates: flown once.
  std::vector<std::string> bytes;
  for (const std::string& f : files) bytes.push_back(read_file(f, "candidate checkpoint"));
  for (const char* f : {"best.bin", "checkpoint.bin"}) {
    std::error_code ec;
    const std::string path = (fs::path(dir) / f).string();
    if (!fs::is_regular_file(path, ec)) continue;
    std::string b = read_file(path, "checkpoint");
    if (std::find(bytes.begin(), bytes.end(), b) != bytes.end()) continue;
    files.push_back(path);
    bytes.push_back(std::move(b));
  }
  if (files.empty()) {
    throw InputError(dir +
                     ": no candidate checkpoints (candidate_<update>.bin, best.bin, checkpoint.bin): not the "
                     "folder of a pinpoint train run");
  }
  return files;
}

namespace {
CandidateRow row_of(const std::string& file, const std::string& world, const std::vector<EpisodeRecord>& records) {
  CandidateRow r;
  r.file = file;
  r.world = world;
  r.summary = summarize(records);
  r.score = train::eval_score(r.summary.pos_err_m.mean, r.summary.vel_err_mps.mean, r.summary.success_rate);
  return r;
}
}  // namespace

Selection select_checkpoint(const std::vector<std::string>& files, const std::vector<SelectionWorld>& worlds,
                            const SelectionOptions& o, WorldCache& cache) {
  if (files.empty() || worlds.empty()) throw InputError("select: no candidate checkpoints or no validation world");
  // Each world (terrain, radiance maps of its suns) is built once for all candidates.
  std::vector<EnvironmentFactory> envs;
  std::vector<std::vector<Scenario>> scenarios;
  for (const SelectionWorld& w : worlds) {
    envs.push_back(environment_factory(cache.world(w.config)));
    scenarios.push_back(sample_scenarios(w.config, o.seed, o.episodes));
  }
  Selection sel;
  double best = 0.0;
  for (std::size_t f = 0; f < files.size(); ++f) {
    std::vector<EpisodeRecord> all;
    for (std::size_t w = 0; w < worlds.size(); ++w) {
      const GuidanceSetup setup = guidance_setup("policy", worlds[w].config, o.arith, files[f], cache);
      BatchOptions bo;
      bo.threads = o.threads;
      const std::string what = files[f] + " on " + worlds[w].name;
      const std::size_t before = (f * worlds.size() + w) * static_cast<std::size_t>(o.episodes);
      const std::size_t total = files.size() * worlds.size() * static_cast<std::size_t>(o.episodes);
      if (o.progress) bo.progress = [&](std::size_t done, std::size_t) { o.progress(what, before + done, total); };
      const std::vector<EpisodeRecord> rec = run_batch(scenarios[w], o.seed, envs[w], setup.make, bo);
      sel.rows.push_back(row_of(files[f], worlds[w].name, rec));
      all.insert(all.end(), rec.begin(), rec.end());
    }
    sel.rows.push_back(row_of(files[f], "all", all));
    if (f == 0 || sel.rows.back().score < best) {
      best = sel.rows.back().score;
      sel.pick = f;
    }
  }
  return sel;
}

std::string selection_csv(const Selection& s) {
  std::string out =
      "file,world,episodes,success_rate,pos_err_mean_m,pos_err_max_m,vel_err_mean_mps,fuel_mean_kg,score,picked\n";
  std::size_t file_index = 0;
  for (std::size_t i = 0; i < s.rows.size(); ++i) {
    const CandidateRow& r = s.rows[i];
    if (i > 0 && r.file != s.rows[i - 1].file) ++file_index;
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s,%s,%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%.9g,%d\n", r.file.c_str(), r.world.c_str(),
                  r.summary.episodes, r.summary.success_rate, r.summary.pos_err_m.mean, r.summary.pos_err_m.max,
                  r.summary.vel_err_mps.mean, r.summary.fuel_kg.mean, r.score, file_index == s.pick ? 1 : 0);
    out += buf;
  }
  return out;
}

}  // namespace pinpoint
