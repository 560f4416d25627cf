#pragma once
// The trials of a multi-trial command (evaluate, sweep, door, door-sweep, delay-sweep) as an
// ordered list of jobs: run on a pool of worker threads (`-j N`), or a shard of them (`--shard
// K/N`) in one process of many. Each job builds its own World and everything it owns, so jobs
// share nothing but the output folder (each writes files of its own name); results are stored
// by job index, so the outputs do not depend on the number of workers or the order in which the
// jobs finish. Configure-time code: allocates, throws, locks.

#include <functional>
#include <string>
#include <vector>

namespace s4c::scenarios {

/// The workers a command runs with: `requested`, or every core when 0
/// (std::thread::hardware_concurrency, at least 1). Throws ConfigError ("-j: ...") below 0.
int ResolveWorkers(int requested);

/// The jobs of one shard: job i (0-based) belongs to shard (i mod count) + 1, so that every
/// shard gets a share of each experiment and controller (a contiguous block would give one
/// shard the long door runs and another the short ones).
struct Shard {
  int index = 1;  ///< K, 1..count
  int count = 1;  ///< N
  bool whole() const { return count == 1; }
  bool Owns(int job) const { return job % count == index - 1; }
  std::string ToString() const { return std::to_string(index) + "/" + std::to_string(count); }
};
/// "K/N" with 1 <= K <= N; "" is the whole run (1/1). Throws ConfigError naming --shard, what
/// it expects and what it found.
Shard ParseShard(const std::string& text);

/// How a command runs its jobs: on how many threads, and which shard of the list.
struct Parallel {
  int workers = 1;  ///< resolved (ResolveWorkers), >= 1
  Shard shard;
};

/// Runs `job(i)` for every i in `selected` (indices into `names`, the command's whole ordered
/// job list) on `workers` threads; `progress(done, total, name)` after each job, in completion
/// order, never two at once. A job that throws does not stop the others: when all have run,
/// throws Error naming every failed job and its message (the others' results are kept by the
/// caller, who stores them by index). While the jobs run, the log memory check
/// (scenarios/memory.h) counts `workers` logs alive at once.
void RunJobs(const std::vector<std::string>& names, const std::vector<int>& selected, int workers,
             const std::function<void(int)>& job, const std::function<void(int, int, const std::string&)>& progress = {});

/// Every job index of `count` jobs that `shard` owns, in order.
std::vector<int> ShardJobs(int count, const Shard& shard);

}  // namespace s4c::scenarios
