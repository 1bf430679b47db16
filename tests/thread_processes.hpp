// tests/thread_processes.hpp - the processes of common/processes.hpp as threads of one
// test: a group of N ranks whose all_gather meets at a barrier, so that the data-parallel
// code (shard exchange, shared rollouts) is tested without MPI. run_ranks(N, f) calls
// f(processes) on N threads and rethrows the first failure.
#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/processes.hpp"

namespace pinpoint::test {

class ThreadGroup {
 public:
  explicit ThreadGroup(int size) : size_(size), slots_(static_cast<std::size_t>(size)) {}
  std::vector<std::string> all_gather(int rank, const std::string& mine) {
    std::unique_lock<std::mutex> lock(m_);
    slots_[static_cast<std::size_t>(rank)] = mine;
    if (++arrived_ == size_) {
      result_ = slots_;
      arrived_ = 0;
      ++generation_;
      cv_.notify_all();
    } else {
      const long g = generation_;
      cv_.wait(lock, [&] { return generation_ != g; });
    }
    return result_;  // no rank can complete the next gather before this one has read it
  }
  int size() const { return size_; }

 private:
  int size_;
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<std::string> slots_, result_;
  int arrived_ = 0;
  long generation_ = 0;
};

class ThreadProcesses final : public Processes {
 public:
  ThreadProcesses(ThreadGroup& g, int rank) : g_(g), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return g_.size(); }
  std::vector<std::string> all_gather(const std::string& mine) override { return g_.all_gather(rank_, mine); }

 private:
  ThreadGroup& g_;
  int rank_;
};

inline void run_ranks(int n, const std::function<void(Processes&)>& f) {
  ThreadGroup group(n);
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(n));
  std::vector<std::thread> threads;
  for (int r = 0; r < n; ++r) {
    threads.emplace_back([&, r] {
      ThreadProcesses p(group, r);
      try {
        f(p);
      } catch (...) {
        errors[static_cast<std::size_t>(r)] = std::current_exception();
      }
    });
  }
  for (auto& t : threads) t.join();
  for (auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace pinpoint::test
