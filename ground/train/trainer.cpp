#include "ground/train/trainer.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <functional>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/error.hpp"
#include "common/file.hpp"
#include "bridge/flight_config.hpp"
#include "common/format.hpp"
#include "common/csv.hpp"
#include "common/output_files.hpp"
#include "sim/optimal/adaptive_guidance.hpp"
#include "sim/zemzev.hpp"
#include "ground/train/agent_guidance.hpp"
#include "ground/train/collection_wire.hpp"

namespace pinpoint::train {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
std::string f(double v) { return format_double(v); }
std::string path_in(const std::string& dir, const char* name) { return (std::filesystem::path(dir) / name).string(); }

std::string read_text(const std::string& path) { return read_file_if_present(path).value_or(std::string()); }
}  // namespace

namespace {
// A CSV file's columns, stated once: each column's name and how a row gives its value.
// The header, the rows and the resume's lookups by name all walk the same table.
template <class Row>
struct CsvSchema {
  struct Column {
    std::string name;
    std::function<std::string(const Row&)> value;
  };
  std::vector<Column> columns;

  void add(std::string name, std::function<std::string(const Row&)> value) {
    columns.push_back({std::move(name), std::move(value)});
  }
  std::string header() const {
    std::string h;
    for (const Column& c : columns) h += (h.empty() ? "" : ",") + c.name;
    return h;
  }
  std::string row(const Row& r) const {
    std::string out;
    for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i].value(r);
    return out;
  }
  std::size_t index(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (columns[i].name == name) return i;
    }
    throw std::logic_error("no CSV column " + name);
  }
};

// The altitude bands of collector.hpp (kAuxBandFirstBin) as column-name suffixes.
constexpr const char* kAuxBandNames[kAuxBands] = {"0_100", "100_500", "500_1000", "1000_2000", "2000_up"};

template <class Row>
void add_aux_columns(CsvSchema<Row>& s) {
  for (int b = 0; b < kAuxBands; ++b) {
    s.add(std::string("aux_pos_rmse_m_") + kAuxBandNames[b], [b](const Row& r) { return f(r.aux.pos_rmse(b)); });
  }
  for (int b = 0; b < kAuxBands; ++b) {
    s.add(std::string("aux_vel_rmse_mps_") + kAuxBandNames[b], [b](const Row& r) { return f(r.aux.vel_rmse(b)); });
  }
}

template <class T>
std::string n(T v) {
  return std::to_string(v);
}

// The counters both files start with.
template <class Row>
void add_count_columns(CsvSchema<Row>& s) {
  s.add("update", [](const Row& r) { return n(r.update); });
  s.add("episodes", [](const Row& r) { return n(r.episodes); });
  s.add("env_steps", [](const Row& r) { return n(r.env_steps); });
}

// The terminal outcomes of a collection (EpisodeStats), in both files.
template <class Row>
void add_outcome_columns(CsvSchema<Row>& s) {
  s.add("pos_err_mean_m", [](const Row& r) { return f(r.pos_mean); });
  s.add("pos_err_max_m", [](const Row& r) { return f(r.pos_max); });
  s.add("vel_err_mean_mps", [](const Row& r) { return f(r.vel_mean); });
  s.add("vel_err_max_mps", [](const Row& r) { return f(r.vel_max); });
  s.add("fuel_mean_kg", [](const Row& r) { return f(r.fuel_mean); });
  s.add("success_rate", [](const Row& r) { return f(r.success); });
}

const CsvSchema<UpdateRow>& train_csv() {
  static const CsvSchema<UpdateRow> s = [] {
    using R = const UpdateRow&;
    CsvSchema<UpdateRow> c;
    add_count_columns(c);
    c.add("mean_return", [](R r) { return f(r.mean_return); });
    add_outcome_columns(c);
    c.add("out_of_terrain", [](R r) { return n(r.out_of_terrain); });
    c.add("kl", [](R r) { return f(r.diag.kl); });
    c.add("clip_fraction", [](R r) { return f(r.diag.clip_fraction); });
    c.add("entropy", [](R r) { return f(r.diag.entropy); });
    c.add("value_loss", [](R r) { return f(r.diag.value_loss); });
    c.add("policy_loss", [](R r) { return f(r.diag.policy_loss); });
    c.add("explained_variance", [](R r) { return f(r.diag.explained_variance); });
    c.add("clip", [](R r) { return f(r.diag.clip); });
    c.add("lr", [](R r) { return f(r.lr); });
    c.add("log_std_mean", [](R r) { return f(r.diag.log_std_mean); });
    c.add("epochs_run", [](R r) { return n(r.diag.epochs_run); });
    c.add("early_stopped", [](R r) { return n(r.diag.early_stopped ? 1 : 0); });
    c.add("teacher_share", [](R r) { return f(r.teacher_share); });
    c.add("teacher_episodes", [](R r) { return n(r.teacher_episodes); });
    c.add("imitation_coef", [](R r) { return f(r.imitation_coef); });
    c.add("imitation_loss", [](R r) { return f(r.diag.imitation_loss); });
    c.add("aux_loss", [](R r) { return f(r.diag.aux_loss); });
    add_aux_columns(c);
    // The measured time split: the last kTimingColumns columns.
    c.add("steps_per_s", [](R r) { return f(r.steps_per_s); });
    c.add("wall_s", [](R r) { return f(r.wall_s); });
    c.add("rollout_s", [](R r) { return f(r.rollout_s); });
    c.add("render_s", [](R r) { return f(r.render_s); });
    c.add("inference_s", [](R r) { return f(r.inference_s); });
    c.add("update_s", [](R r) { return f(r.update_s); });
    return c;
  }();
  return s;
}

const CsvSchema<EvalRow>& eval_csv() {
  static const CsvSchema<EvalRow> s = [] {
    using R = const EvalRow&;
    CsvSchema<EvalRow> c;
    add_count_columns(c);
    c.add("wall_s", [](R r) { return f(r.wall_s); });
    add_outcome_columns(c);
    add_aux_columns(c);
    c.add("score", [](R r) { return f(r.score); });
    c.add("best", [](R r) { return n(r.best ? 1 : 0); });
    return c;
  }();
  return s;
}
}  // namespace

const std::string& train_csv_header() {
  static const std::string h = train_csv().header();
  return h;
}
const std::string& eval_csv_header() {
  static const std::string h = eval_csv().header();
  return h;
}
std::string UpdateRow::csv() const { return train_csv().row(*this); }
std::string EvalRow::csv() const { return eval_csv().row(*this); }

EpisodeStats episode_stats(const std::vector<EpisodeOutcome>& episodes) {
  EpisodeStats s;
  for (const auto& e : episodes) {
    s.mean_return += e.record.total_reward;
    s.pos_mean += e.record.pos_err_m;
    s.pos_max = std::max(s.pos_max, e.record.pos_err_m);
    s.vel_mean += e.record.vel_err_mps;
    s.vel_max = std::max(s.vel_max, e.record.vel_err_mps);
    s.fuel_mean += e.record.fuel_kg;
    s.success += e.record.success ? 1.0 : 0.0;
    s.out_of_terrain += e.out_of_terrain ? 1 : 0;
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, episodes.size()));
  s.mean_return /= n;
  s.pos_mean /= n;
  s.vel_mean /= n;
  s.fuel_mean /= n;
  s.success /= n;
  return s;
}

namespace {

// The update index that starts a log row (a whole number >= 1, or the row is refused).
std::int64_t row_update(const std::string& line, const std::string& source, std::size_t line_no) {
  const std::string first = line.substr(0, line.find(','));
  std::int64_t u = 0;
  const auto [end, err] = std::from_chars(first.data(), first.data() + first.size(), u);
  if (err != std::errc() || end != first.data() + first.size() || u < 1) {
    throw InputError(source + ":" + std::to_string(line_no) + ": not a row of this log (update '" +
                     first.substr(0, 40) + "'): the file was edited or damaged; not resumed");
  }
  return u;
}

// Rows of a CSV whose first column is an update index <= `last` (resume drops later ones:
// their updates were never checkpointed). A kept row must have the header's columns.
std::string rows_up_to(const std::string& text, const std::string& header, std::int64_t last, const std::string& source,
                       const std::function<void(const std::string&)>& each = {}) {
  std::istringstream in(text);
  std::string line, out = header + "\n";
  const auto columns = std::count(header.begin(), header.end(), ',') + 1;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    if (++line_no == 1 || line.empty()) continue;
    if (row_update(line, source, line_no) > last) continue;
    const auto cells = std::count(line.begin(), line.end(), ',') + 1;
    if (cells != columns) {
      throw InputError(source + ":" + std::to_string(line_no) + ": a row of " + std::to_string(cells) +
                       " columns, the header has " + std::to_string(columns) + " (cut or edited); not resumed");
    }
    out += line + "\n";
    if (each) each(line);
  }
  return out;
}
// Rows 1 .. updates, each once and in order: the log is written before the checkpoint,
// so a row of a checkpointed update can only be missing if the file was damaged.
void check_rows_complete(const std::string& csv, std::int64_t updates, const std::string& path) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::int64_t expect = 1;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (std::atoll(line.substr(0, line.find(',')).c_str()) != expect) break;  // rows_up_to checked them
    ++expect;
  }
  if (expect != updates + 1) {
    throw InputError(path + ": the row of update " + std::to_string(expect) + " is missing or out of order, but the " +
                     "checkpoint is at update " + std::to_string(updates) +
                     " (a log damaged, or written by a build that lost rows on a kill); not resumed");
  }
}
}  // namespace

Trainer::Trainer(const Config& config, const TrainConfig& tc, std::uint64_t seed, std::string out_dir,
                 const EnvironmentFactory& make_env, Processes* processes)
    : Trainer(config, tc, seed, std::move(out_dir), make_env, true, processes) {}

Trainer::Trainer(const Config& config, const TrainConfig& tc, std::uint64_t seed, std::string out_dir,
                 const EnvironmentFactory& make_env, bool fresh, Processes* processes)
    : config_(config), tc_(tc), seed_(seed), dir_(std::move(out_dir)), procs_(processes ? processes : &alone_) {
  if (procs_->size() > tc_.ppo.shards) {
    throw InputError("[train] update_shards = " + std::to_string(tc_.ppo.shards) + " with " +
                     std::to_string(procs_->size()) + " processes: every process computes at least one shard of " +
                     "each minibatch, so update_shards must be >= the process count (a multiple of it balances "
                     "the work; results depend on update_shards, not on the process count)");
  }
  if (procs_->writer())
    prepare_output_dir(dir_, {"checkpoint.bin", "best.bin", "train.csv", "eval.csv", "config.toml", "train.toml"});
  agent_ = std::make_unique<Agent>(tc_, seed_);
  if (procs_->size() > 1) agent_->set_processes(procs_);
  collector_ = std::make_unique<Collector>(config_, make_env, tc_.mode, tc_.threads, tc_.reward_scale);
  check_teacher_file(fresh);
  collector_->set_teacher(make_teacher(tc_, config_));
  // The image policy is the flight network: a world it cannot fly is refused before training.
  if (tc_.mode == Mode::kImage) (void)flight_config(config_, "train (world configuration)");
  if (tc_.mode == Mode::kImage && !config_.camera.enabled) {
    std::fprintf(stderr,
                 "train: WARNING: image mode without a camera (camera.enabled = false): the policy sees an all-zero "
                 "image\n");
  }
  if (fresh && procs_->writer()) {
    write_file_atomic(path_in(dir_, "config.toml"), to_toml(config_));
    write_file_atomic(path_in(dir_, "train.toml"), train_config_toml(tc_));
    csv_ = train_csv_header() + "\n";
    write_file_atomic(csv_path(), csv_);
    eval_csv_ = eval_csv_header() + "\n";
    if (tc_.eval_every > 0) write_file_atomic(eval_csv_path(), eval_csv_);
  }
}

std::unique_ptr<Trainer> Trainer::resume(const std::string& out_dir, const FactoryMaker& make_factory, int threads,
                                         Processes* processes) {
  const std::string path = path_in(out_dir, "checkpoint.bin");
  const Checkpoint ck = read_checkpoint(path);
  const Config config = parse_config(ck.config_toml, path + " (config)");
  TrainConfig tc = parse_train_config(ck.train_toml, path + " (train)");
  if (threads > 0) tc.threads = threads;
  std::unique_ptr<Trainer> t(new Trainer(config, tc, ck.seed, out_dir, make_factory(config), false, processes));
  restore(ck, *t->agent_, path);
  t->updates_ = ck.updates;
  t->episodes_ = ck.episodes;
  t->env_steps_ = ck.env_steps;
  t->wall_s_ = ck.wall_s;
  t->warmed_up_ = ck.warmed_up;
  // Keep the rows of updates 1 .. ck.updates (a later row belongs to an update whose
  // checkpoint was never written); the best evaluation score comes back from eval.csv.
  t->csv_ = rows_up_to(read_text(t->csv_path()), train_csv_header(), ck.updates, t->csv_path());
  check_rows_complete(t->csv_, ck.updates, t->csv_path());
  Trainer* tp = t.get();
  const std::size_t pos = eval_csv().index("pos_err_mean_m"), vel = eval_csv().index("vel_err_mean_mps"),
                    success = eval_csv().index("success_rate"), upd = eval_csv().index("update");
  const std::size_t cells = std::max({pos, vel, success, upd}) + 1;
  t->eval_csv_ = rows_up_to(read_text(t->eval_csv_path()), eval_csv_header(), ck.updates, t->eval_csv_path(),
                            [&](const std::string& line) {
                              // The score of each row under today's rule (eval_score) from its pos, vel and success
                              // columns, not its score column: a rule changed since keeps one scale.
                              std::vector<double> v;
                              std::istringstream in(line);
                              std::string cell;
                              while (std::getline(in, cell, ',') && v.size() < cells) v.push_back(std::stod(cell));
                              if (v.size() != cells) return;
                              const double score = eval_score(v[pos], v[vel], v[success]);
                              tp->best_score_ = std::min(tp->best_score_, score);
                              tp->scores_.push_back({static_cast<std::int64_t>(v[upd]), score});
                            });
  if (t->procs_->writer()) {
    // Candidates of evaluations past the checkpoint go with their rows.
    prune_candidates(out_dir, top_candidates(t->scores_, tc.keep_candidates));
    if (tc.eval_every > 0) write_file_atomic(t->eval_csv_path(), t->eval_csv_);
    write_file_atomic(t->csv_path(), t->csv_);
  }
  return t;
}

GuidanceFactory Trainer::make_teacher(const TrainConfig& tc, const Config& config) {
  if (!tc.has_teacher()) return {};
  if (is_zemzev_law(tc.teacher)) {
    const ZemZevParams p = zemzev_law_params(config, tc.teacher);
    return [p] { return std::make_unique<ZemZevGuidance>(p); };
  }
  if (tc.teacher == "adaptive" || tc.teacher == "adaptive-informed") {
    const AdaptiveParams p = adaptive_params(config, tc.teacher == "adaptive-informed");
    return [p] { return std::make_unique<AdaptiveGuidance>(p); };
  }
  const Checkpoint ck = read_checkpoint(tc.teacher);
  if (ck.mode != mode_name(Mode::kState)) {
    throw InputError(tc.teacher +
                     ": field 'train.teacher': a teacher checkpoint must be state mode (privileged "
                     "state), this one is '" +
                     ck.mode + "'");
  }
  std::shared_ptr<const Agent> agent = restore_agent(ck, tc.teacher);
  return agent_guidance_factory(agent, config);
}

std::string Trainer::checkpoint_path() const { return path_in(dir_, "checkpoint.bin"); }
std::string Trainer::csv_path() const { return path_in(dir_, "train.csv"); }
std::string Trainer::eval_csv_path() const { return path_in(dir_, "eval.csv"); }
std::string Trainer::best_path() const { return path_in(dir_, "best.bin"); }

void Trainer::keep_candidate(const Checkpoint& ck) {
  if (tc_.keep_candidates <= 0) return;
  const std::vector<std::int64_t> keep = top_candidates(scores_, tc_.keep_candidates);
  if (std::find(keep.begin(), keep.end(), updates_) != keep.end())
    write_checkpoint(path_in(dir_, candidate_name(updates_).c_str()), ck);
  prune_candidates(dir_, keep);
}

Collection Trainer::collect(std::uint64_t family, std::int64_t first, int count, const CollectOptions& options) {
  return collect_shared(*procs_, *collector_, *agent_, seed_, family, first, count, options);
}

bool Trainer::agreed(bool rank0_says) {
  if (procs_->size() == 1) return rank0_says;
  return procs_->all_gather(rank0_says ? "1" : "0").front() == "1";
}

namespace {
// The landing statistics both rows report (train.csv's and eval.csv's), one definition.
template <class Row>
void put_landing_stats(const EpisodeStats& st, Row& row) {
  row.pos_mean = st.pos_mean;
  row.pos_max = st.pos_max;
  row.vel_mean = st.vel_mean;
  row.vel_max = st.vel_max;
  row.fuel_mean = st.fuel_mean;
  row.success = st.success;
}
}  // namespace

EvalRow Trainer::evaluate() {
  CollectOptions deterministic;
  deterministic.deterministic = true;
  const Collection c = collect(kEvalFamily, 0, tc_.eval_episodes, deterministic);
  EvalRow row;
  row.update = updates_;
  row.episodes = episodes_;
  row.env_steps = env_steps_;
  row.wall_s = wall_s_;
  put_landing_stats(episode_stats(c.episodes), row);
  row.aux = c.aux;
  row.score = eval_score(row.pos_mean, row.vel_mean, row.success);
  return row;
}

Checkpoint Trainer::checkpoint() {
  Checkpoint ck;
  ck.mode = mode_name(tc_.mode);
  ck.config_toml = to_toml(config_);
  ck.train_toml = train_config_toml(tc_);
  ck.seed = seed_;
  ck.updates = updates_;
  ck.episodes = episodes_;
  ck.env_steps = env_steps_;
  ck.wall_s = wall_s_;
  ck.warmed_up = warmed_up_;
  capture(*agent_, ck);
  return ck;
}

void Trainer::warm_up() {
  if (warmed_up_) return;
  if (tc_.normaliser_warmup_episodes > 0) {
    const Collection c = collect(kWarmupFamily, 0, tc_.normaliser_warmup_episodes, CollectOptions{});
    agent_->update_statistics(c.raw_pixels, c.raw_vec, c.raw_state, c.raw_critic);
  }
  warmed_up_ = true;
}

namespace {
std::string non_finite_diagnostic(const ppo::UpdateDiagnostics& d) {
  const std::pair<const char*, double> terms[] = {{"policy loss", d.policy_loss},
                                                  {"value loss", d.value_loss},
                                                  {"imitation loss", d.imitation_loss},
                                                  {"auxiliary loss", d.aux_loss},
                                                  {"KL", d.kl},
                                                  {"gradient norm", d.grad_norm}};
  for (const auto& [name, v] : terms) {
    if (!std::isfinite(v)) return std::string(name) + " = " + format_double(v);
  }
  return "";
}
}  // namespace

void Trainer::check_teacher_file(bool fresh) {
  if (!tc_.has_teacher() || tc_.builtin_teacher()) return;
  check_readable_file(tc_.teacher, "the teacher checkpoint");
  const std::string bytes = read_file(tc_.teacher, "the teacher checkpoint");
  (void)parse_checkpoint(bytes, tc_.teacher);  // verified: its trailer is the checksum of its bytes
  std::string sum;
  for (std::size_t i = bytes.size() - 8; i < bytes.size(); ++i) {
    char b[3];
    std::snprintf(b, sizeof b, "%02x", static_cast<unsigned char>(bytes[i]));
    sum += b;
  }
  if (fresh && tc_.teacher_checksum.empty()) {
    tc_.teacher_checksum = sum;
  } else if (tc_.teacher_checksum != sum) {
    throw InputError(tc_.teacher +
                     ": field 'train.teacher': the teacher checkpoint changed since the run started (checksum " + sum +
                     ", recorded " + tc_.teacher_checksum + "); restore it, or start a new run");
  }
}

void Trainer::check_finite(const ppo::UpdateDiagnostics& d, std::int64_t update) const {
  std::string what = non_finite_diagnostic(d);
  for (const auto& p : agent_->params()) {
    for (Eigen::Index i = 0; i < p.size && what.empty(); ++i) {
      if (!std::isfinite(p.value[i])) what = std::string("parameter ") + p.name + "[" + std::to_string(i) + "]";
    }
  }
  if (what.empty()) return;
  throw InputError(dir_ + ": update " + std::to_string(update) + " diverged (" + what +
                   " is not finite); the run stops and " + "checkpoint.bin keeps update " + std::to_string(update - 1) +
                   ": lower [train] lr, the loss coefficients or reward_scale, or resume with other ones");
}

namespace {
// train.csv's row of one update: the episodes' statistics, the update's diagnostics and
// schedule, and where the time went.
UpdateRow update_row(const Collection& col, const ppo::UpdateDiagnostics& d, const UpdateSchedule& sched, double lr,
                     double last_update_s, double update_s) {
  UpdateRow row;
  const EpisodeStats st = episode_stats(col.episodes);
  put_landing_stats(st, row);
  row.mean_return = st.mean_return;
  row.out_of_terrain = st.out_of_terrain;
  row.diag = d;
  row.lr = lr;
  row.teacher_share = sched.teacher_share;
  row.teacher_episodes = col.teacher_episodes;
  row.imitation_coef = sched.terms.imitation;
  row.aux = col.aux;
  row.steps_per_s = last_update_s > 0 ? static_cast<double>(col.steps()) / last_update_s : 0.0;
  row.rollout_s = col.timing.wall_s;
  row.render_s = col.timing.render_s;
  row.inference_s = col.timing.inference_s;
  row.update_s = update_s;
  return row;
}
}  // namespace

// An evaluation, before the checkpoint (a run killed in between repeats it): best.bin, the
// candidates and eval.csv.
void Trainer::evaluate_and_keep(const std::function<void(const EvalRow&)>& on_eval) {
  const bool writer = procs_->writer();
  const Checkpoint ck = writer ? checkpoint() : Checkpoint{};
  const auto te = Clock::now();
  EvalRow ev = evaluate();
  wall_s_ += since(te);
  ev.best = ev.score < best_score_;
  if (ev.best) {
    best_score_ = ev.score;
    if (writer) write_checkpoint(best_path(), ck);
  }
  scores_.push_back({updates_, ev.score});
  if (writer) keep_candidate(ck);
  eval_csv_ += ev.csv() + "\n";
  if (writer) write_file_atomic(eval_csv_path(), eval_csv_);
  if (on_eval && writer) on_eval(ev);
}

void Trainer::run(const Budget& budget, const std::function<void(const UpdateRow&)>& on_update,
                  const std::function<void(const EvalRow&)>& on_eval) {
  const auto session0 = Clock::now();
  double last_update_s = 0.0;
  const auto t_warm = Clock::now();
  warm_up();
  wall_s_ += since(t_warm);
  const int E = tc_.episodes_per_update;
  for (;;) {
    if (budget.updates >= 0 && updates_ >= budget.updates) break;
    // Each rank's clock differs: rank 0's says when the time is up, for all.
    if (budget.minutes >= 0.0 && agreed(since(session0) + last_update_s > 60.0 * budget.minutes)) break;
    const auto t0 = Clock::now();
    const UpdateSchedule sched = update_schedule(tc_, updates_);
    CollectOptions opt;
    opt.imitation = sched.imitation_only;
    opt.teacher_share = sched.teacher_share;
    opt.imitation_noise = tc_.imitation_noise;
    opt.saturate_labels = tc_.saturate_labels;
    opt.hard_failure_share = tc_.hard_failure_share;
    Collection col = collect(kTrainFamily, updates_ * E, E, opt);
    agent_->update_statistics(col.raw_pixels, col.raw_vec, col.raw_state, col.raw_critic);
    const double lr = learning_rate(tc_, updates_);
    agent_->set_lr(lr);
    const auto tu = Clock::now();
    const ppo::UpdateDiagnostics d = agent_->update(col.storage, updates_, sched.terms);
    check_finite(d, updates_ + 1);
    const double update_s = since(tu);
    ++updates_;
    episodes_ += E;
    env_steps_ += col.steps();
    last_update_s = since(t0);
    wall_s_ += last_update_s;

    UpdateRow row = update_row(col, d, sched, lr, last_update_s, update_s);
    row.update = updates_;
    row.episodes = episodes_;
    row.env_steps = env_steps_;
    row.wall_s = wall_s_;

    if (tc_.eval_every > 0 && updates_ % tc_.eval_every == 0) evaluate_and_keep(on_eval);
    // The log row before the checkpoint: the checkpoint is the commit. A kill in between
    // leaves a row past the checkpoint, which resume drops and the repeated update writes
    // again; the other order would lose the row for good.
    csv_ += row.csv() + "\n";
    if (!procs_->writer()) continue;
    write_file_atomic(csv_path(), csv_);
    write_checkpoint(checkpoint_path(), checkpoint());
    if (on_update) on_update(row);
  }
}

}  // namespace pinpoint::train
