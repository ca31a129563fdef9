// A fixed set of worker threads that run one parallel job after another: the walk optimiser
// splits every gradient evaluation (about 3 ms) over the cores, 1,200 times in a walk, and
// starting fresh threads for each cost more than the second core gave back (measured in
// docs/experiments.md, "Walking").
#pragma once
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace lw {

class WorkerPool {
 public:
  // `threads` counts the calling thread: WorkerPool(2) starts one worker.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return int(workers_.size()) + 1; }
  // Calls task(i) for i in [0, threads()): i = 0 on the calling thread, the others on the
  // workers; returns when all are done. The first exception thrown by a task is rethrown here.
  // Not reentrant: a task must not call run() on its own pool.
  void run(const std::function<void(int)>& task);

 private:
  void workerLoop(int index);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* task_ = nullptr;
  unsigned long generation_ = 0;
  int pending_ = 0;
  bool stopping_ = false;
  std::exception_ptr error_;
};

}  // namespace lw
