#include <s4c/scenarios/jobs.h>

#include <s4c/controller/common.h>
#include <s4c/scenarios/memory.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <new>
#include <thread>

namespace s4c::scenarios {

int ResolveWorkers(int requested) {
  if (requested < 0) throw ConfigError("-j: expected 0 (every core) or a number of workers >= 1, found " + std::to_string(requested));
  if (requested > 0) return requested;
  const unsigned cores = std::thread::hardware_concurrency();
  return cores > 0 ? static_cast<int>(cores) : 1;
}

Shard ParseShard(const std::string& text) {
  if (text.empty()) return {};
  const std::string expected = "--shard: expected K/N with 1 <= K <= N (shard K of N), found '" + text + "'";
  const auto slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) throw ConfigError(expected);
  auto whole = [&](const std::string& part) {
    for (char c : part)
      if (c < '0' || c > '9') throw ConfigError(expected);
    if (part.size() > 6) throw ConfigError(expected + " (at most 999999 shards)");
    return std::atoi(part.c_str());
  };
  Shard s;
  s.index = whole(text.substr(0, slash));
  s.count = whole(text.substr(slash + 1));
  if (s.count < 1 || s.index < 1 || s.index > s.count)
    throw ConfigError(expected + (s.index > s.count ? " (K is larger than N)" : " (K and N start at 1)"));
  return s;
}

std::vector<int> ShardJobs(int count, const Shard& shard) {
  std::vector<int> jobs;
  for (int i = 0; i < count; ++i)
    if (shard.Owns(i)) jobs.push_back(i);
  return jobs;
}

void RunJobs(const std::vector<std::string>& names, const std::vector<int>& selected, int workers,
             const std::function<void(int)>& job, const std::function<void(int, int, const std::string&)>& progress) {
  const int total = static_cast<int>(selected.size());
  const int threads = std::max(1, std::min(workers, total));
  std::mutex mutex;  // guards done, failures and the progress callback
  int done = 0;
  std::vector<std::pair<int, std::string>> failures;  // (job, message)
  std::atomic<int> next{0};
  auto work = [&] {
    for (int k = next++; k < total; k = next++) {
      const int i = selected[static_cast<size_t>(k)];
      std::string failure;
      try {
        job(i);
      } catch (const std::bad_alloc&) {
        failure = OutOfMemoryMessage("running it");
      } catch (const std::exception& e) {
        failure = e.what();
      } catch (...) {
        failure = "unknown exception";
      }
      std::lock_guard<std::mutex> lock(mutex);
      if (!failure.empty()) failures.emplace_back(i, failure);
      ++done;
      if (progress) progress(done, total, names[static_cast<size_t>(i)] + (failure.empty() ? "" : ": FAILED"));
    }
  };
  {
    const ConcurrentLogs logs(threads);
    if (threads == 1) {
      work();
    } else {
      std::vector<std::thread> pool;
      for (int t = 0; t < threads; ++t) pool.emplace_back(work);
      for (auto& t : pool) t.join();
    }
  }
  if (failures.empty()) return;
  std::sort(failures.begin(), failures.end());
  std::string message = std::to_string(failures.size()) + " of " + std::to_string(total) + " jobs failed (the other " +
                        std::to_string(total - static_cast<int>(failures.size())) + " ran to the end):";
  for (const auto& [i, what] : failures) message += "\n  " + names[static_cast<size_t>(i)] + ": " + what;
  throw Error(message);
}

}  // namespace s4c::scenarios
