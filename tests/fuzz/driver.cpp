// tests/fuzz/driver.cpp - a main() for the fuzz harnesses when they are not linked with
// libFuzzer (plain g++ builds and the ctests fuzz_<name>): seeded random mutations of a
// seed corpus, no coverage feedback. Same seed, same inputs: a finding is reproducible
// with the printed seed and execution index (the input is also written to a file).
//
//   fuzz_<name> --runs N --seed S --corpus DIR [--corpus DIR2] [--max-len L]
//               [--timeout-s T] [--crash-dir D] [FILE...]
// FILE arguments are run once each (replay of a saved input) and nothing else.
// Mutations: bit flips, byte sets (random or boundary values), insertion and deletion
// of runs, truncation, splicing two corpus inputs, copying a run inside the input.
// A finding is a crash (signal, including the harnesses' FUZZ_CHECK aborts), an
// exception escaping the harness, or one execution longer than --timeout-s.
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <chrono>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

struct Options {
  std::uint64_t runs = 10000;
  std::uint64_t seed = 1;
  std::vector<std::string> corpus_dirs;
  std::vector<std::string> replay;
  std::size_t max_len = 4096;
  unsigned timeout_s = 25;
  std::string crash_dir = ".";
};

using Bytes = std::vector<std::uint8_t>;

// The input under test, for the signal handler (written out with async-signal-safe calls).
const Bytes* g_current = nullptr;
char g_crash_path[4096];

class Rng {  // splitmix64: small, fast, fully determined by the seed
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }

 private:
  std::uint64_t s_;
};

void save_current() {
  if (g_current == nullptr) return;
  const int fd = ::open(g_crash_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return;
  const std::uint8_t* p = g_current->data();
  std::size_t left = g_current->size();
  while (left > 0) {
    const ssize_t w = ::write(fd, p, left);
    if (w <= 0) break;
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  ::close(fd);
}

extern "C" void on_signal(int sig) {
  const char* what = sig == SIGALRM ? "fuzz driver: FINDING: timeout (hang), input saved to "
                                    : "fuzz driver: FINDING: crash signal, input saved to ";
  save_current();
  (void)!::write(2, what, std::strlen(what));
  (void)!::write(2, g_crash_path, std::strlen(g_crash_path));
  (void)!::write(2, "\n", 1);
  std::signal(sig, SIG_DFL);
  if (sig == SIGALRM) ::_exit(1);
  std::raise(sig);
}

void install_handlers() {
  for (int sig : {SIGSEGV, SIGABRT, SIGFPE, SIGBUS, SIGILL, SIGALRM}) std::signal(sig, on_signal);
}

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "fuzz driver: %s\nusage: --runs N --seed S --corpus DIR [--corpus DIR2] "
               "[--max-len L] [--timeout-s T] [--crash-dir D] [FILE...]\n",
               why);
  std::exit(2);
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    auto value = [&]() -> std::string {
      if (!has_value) usage(("missing value after " + a).c_str());
      return argv[++i];
    };
    if (a == "--runs")
      o.runs = std::stoull(value());
    else if (a == "--seed")
      o.seed = std::stoull(value());
    else if (a == "--corpus")
      o.corpus_dirs.push_back(value());
    else if (a == "--max-len")
      o.max_len = std::stoull(value());
    else if (a == "--timeout-s")
      o.timeout_s = static_cast<unsigned>(std::stoul(value()));
    else if (a == "--crash-dir")
      o.crash_dir = value();
    else if (a.rfind("--", 0) == 0)
      usage(("unknown option " + a).c_str());
    else
      o.replay.push_back(a);
  }
  if (o.max_len == 0) usage("--max-len must be > 0");
  return o;
}

Bytes read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Every regular file of the folders, in name order (the order is part of the seed).
std::vector<Bytes> load_corpus(const Options& o) {
  std::vector<std::filesystem::path> files;
  for (const std::string& dir : o.corpus_dirs) {
    if (!std::filesystem::is_directory(dir)) usage(("not a folder: " + dir).c_str());
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.is_regular_file()) files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  std::vector<Bytes> corpus;
  for (const auto& f : files) corpus.push_back(read_bytes(f));
  if (corpus.empty()) corpus.emplace_back();
  return corpus;
}

std::uint8_t interesting_byte(Rng& r) {
  static const std::uint8_t v[] = {0x00, 0x01, 0x7F, 0x80, 0xFF, 0xFE, 0x20, 0x0A,
                                   0x2C, 0x3D, 0x22, 0x5B, 0x2D, 0x2E, 0x30, 0x39};
  return r.below(2) == 0 ? v[r.below(sizeof v)] : static_cast<std::uint8_t>(r.next());
}

// One mutation of `b` in place; `other` is a second corpus input for splicing.
void mutate_once(Bytes& b, const Bytes& other, Rng& r) {
  const std::size_t n = b.size();
  switch (r.below(7)) {
    case 0:  // bit flip
      if (n > 0) b[r.below(n)] ^= static_cast<std::uint8_t>(1u << r.below(8));
      break;
    case 1:  // byte set
      if (n > 0) b[r.below(n)] = interesting_byte(r);
      break;
    case 2: {  // insert a run (random bytes or one repeated byte)
      const std::size_t at = r.below(n + 1), len = 1 + r.below(16);
      const bool same = r.below(2) == 0;
      const std::uint8_t fill = interesting_byte(r);
      Bytes run(len);
      for (auto& x : run) x = same ? fill : static_cast<std::uint8_t>(r.next());
      b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), run.begin(), run.end());
      break;
    }
    case 3: {  // delete a run
      if (n == 0) break;
      const std::size_t at = r.below(n), len = 1 + r.below(std::min<std::size_t>(n - at, 32));
      b.erase(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + len));
      break;
    }
    case 4:  // truncate
      b.resize(r.below(n + 1));
      break;
    case 5: {  // splice: a prefix of this input, a suffix of the other
      const std::size_t cut = r.below(n + 1), from = r.below(other.size() + 1);
      b.resize(cut);
      b.insert(b.end(), other.begin() + static_cast<std::ptrdiff_t>(from), other.end());
      break;
    }
    default: {  // copy a run inside the input
      if (n < 2) break;
      const std::size_t src = r.below(n), dst = r.below(n);
      const std::size_t len = std::min({n - src, n - dst, 1 + r.below(16)});
      std::memmove(b.data() + dst, b.data() + src, len);
      break;
    }
  }
}

struct Stats {
  std::uint64_t execs = 0;
  std::size_t max_len_seen = 0;
  std::uint64_t digest = 0xcbf29ce484222325ULL;  // FNV-1a 64 of every input (same seed, same digest)
};

// Runs one input; an exception escaping the harness is a finding (exit 1).
void run_one(const Bytes& input, const Options& o, Stats& st) {
  g_current = &input;
  ::alarm(o.timeout_s);
  try {
    LLVMFuzzerTestOneInput(input.data(), input.size());
  } catch (const std::exception& e) {
    save_current();
    std::fprintf(stderr, "fuzz driver: FINDING: exception escaped the harness: %s; input saved to %s\n", e.what(),
                 g_crash_path);
    std::exit(1);
  } catch (...) {
    save_current();
    std::fprintf(stderr, "fuzz driver: FINDING: non-standard exception escaped; input saved to %s\n", g_crash_path);
    std::exit(1);
  }
  ::alarm(0);
  g_current = nullptr;
  ++st.execs;
  st.max_len_seen = std::max(st.max_len_seen, input.size());
  for (const std::uint8_t b : input) st.digest = (st.digest ^ b) * 0x100000001b3ULL;
  st.digest = (st.digest ^ 0xFFu) * 0x100000001b3ULL;  // input boundary
}

void set_crash_path(const Options& o, std::uint64_t exec) {
  std::snprintf(g_crash_path, sizeof g_crash_path, "%s/crash-seed%llu-exec%llu", o.crash_dir.c_str(),
                static_cast<unsigned long long>(o.seed), static_cast<unsigned long long>(exec));
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void fuzz(const Options& o, const std::vector<Bytes>& corpus) {
  Rng rng(o.seed);
  Stats st;
  const auto t0 = std::chrono::steady_clock::now();
  double next_report = 1.0;
  for (std::size_t i = 0; i < corpus.size(); ++i) {  // every seed once, unmutated
    set_crash_path(o, st.execs);
    run_one(corpus[i], o, st);
  }
  Bytes input;
  while (st.execs < o.runs) {
    input = corpus[rng.below(corpus.size())];
    const Bytes& other = corpus[rng.below(corpus.size())];
    const std::size_t mutations = 1 + rng.below(rng.below(4) == 0 ? 16 : 4);
    for (std::size_t m = 0; m < mutations; ++m) mutate_once(input, other, rng);
    if (input.size() > o.max_len) input.resize(o.max_len);
    set_crash_path(o, st.execs);
    run_one(input, o, st);
    const double t = seconds_since(t0);
    if (t >= next_report) {
      std::fprintf(stderr, "#%llu  %.0f exec/s  corpus %zu  max len %zu\n", static_cast<unsigned long long>(st.execs),
                   static_cast<double>(st.execs) / t, corpus.size(), st.max_len_seen);
      next_report = t < 10.0 ? t + 1.0 : t + 10.0;
    }
  }
  const double t = seconds_since(t0);
  std::printf(
      "fuzz done: %llu executions in %.2f s (%.0f exec/s), seed %llu, corpus %zu, max len %zu, "
      "inputs digest %016llx, 0 findings\n",
      static_cast<unsigned long long>(st.execs), t, t > 0.0 ? static_cast<double>(st.execs) / t : 0.0,
      static_cast<unsigned long long>(o.seed), corpus.size(), st.max_len_seen,
      static_cast<unsigned long long>(st.digest));
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_options(argc, argv);
  install_handlers();
  if (!o.replay.empty()) {
    Stats st;
    for (const std::string& f : o.replay) {
      std::snprintf(g_crash_path, sizeof g_crash_path, "%s", f.c_str());
      run_one(read_bytes(f), o, st);
      std::printf("replayed %s: no finding\n", f.c_str());
    }
    return 0;
  }
  fuzz(o, load_corpus(o));
  return 0;
}
