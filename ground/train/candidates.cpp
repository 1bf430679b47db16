#include "ground/train/candidates.hpp"

#include <algorithm>
#include <filesystem>

#include "common/error.hpp"
#include "common/output_files.hpp"

namespace pinpoint::train {
namespace fs = std::filesystem;

namespace {
constexpr const char* kPrefix = "candidate_";
constexpr const char* kSuffix = ".bin";

bool all_digits(const std::string& s) { return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos; }

// candidate_<u>.bin or its temporary candidate_<u>.bin.tmp.<pid>: the update, else -1.
std::int64_t update_of_file_or_temp(const std::string& name) {
  const std::string target = temp_file_target(name);
  return candidate_update(target.empty() ? name : target);
}
}  // namespace

std::vector<std::int64_t> top_candidates(const std::vector<ScoredUpdate>& scored, int k) {
  std::vector<ScoredUpdate> s = scored;
  std::stable_sort(s.begin(), s.end(), [](const ScoredUpdate& a, const ScoredUpdate& b) { return a.score < b.score; });
  if (k < 0) k = 0;
  if (s.size() > static_cast<std::size_t>(k)) s.resize(static_cast<std::size_t>(k));
  std::vector<std::int64_t> out;
  for (const ScoredUpdate& u : s) out.push_back(u.update);
  std::sort(out.begin(), out.end());
  return out;
}

std::string candidate_name(std::int64_t update) { return kPrefix + std::to_string(update) + kSuffix; }

std::int64_t candidate_update(const std::string& name) {
  const std::string prefix = kPrefix, suffix = kSuffix;
  if (name.size() <= prefix.size() + suffix.size()) return -1;
  if (name.compare(0, prefix.size(), prefix) != 0) return -1;
  if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return -1;
  const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (!all_digits(digits) || digits.size() > 15) return -1;
  return std::stoll(digits);
}

std::vector<std::int64_t> candidate_updates(const std::string& dir) {
  std::vector<std::int64_t> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::int64_t u = candidate_update(it->path().filename().string());
    if (u >= 0 && it->is_regular_file()) out.push_back(u);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void prune_candidates(const std::string& dir, const std::vector<std::int64_t>& keep) {
  std::vector<fs::path> doomed;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::int64_t u = update_of_file_or_temp(name);
    const bool temp = !temp_file_target(name).empty();
    if (u < 0 || !it->is_regular_file()) continue;
    // A temporary goes only when its writer died (common/output_files: the same sweep as
    // every output folder's); a candidate when it is no longer among the best.
    if (temp ? is_stale_temp(name) : std::find(keep.begin(), keep.end(), u) == keep.end()) doomed.push_back(it->path());
  }
  for (const fs::path& p : doomed) {
    std::error_code rm;
    fs::remove(p, rm);
    if (rm) throw InputError(p.string() + ": cannot remove this candidate checkpoint: " + rm.message());
  }
}

}  // namespace pinpoint::train
