#pragma once
// The search of one solver rank on its own thread (docs/cfd_bridge.md, "Search"):
// while the flow step of exchange k runs on the main thread, this thread
// locates exchange k+1's points and plans their deposition and sampling, so
// the plans are ready when the step ends. One job at a time: submit() hands
// it over, result() waits for it (on a condition variable: the waiting
// thread sleeps). The job only reads the grid, the mask and the locator,
// which no one writes after set-up; it makes no MPI call (the solver asks
// for MPI_THREAD_FUNNELED). Without a thread (sequential) the same job runs
// inside result().

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace pilcfd::cfd {

class SearchThread {
 public:
  explicit SearchThread(bool threaded);
  ~SearchThread();
  SearchThread(const SearchThread&) = delete;
  SearchThread& operator=(const SearchThread&) = delete;

  // Starts `job` (the previous one must have been collected by result():
  // std::logic_error otherwise).
  void submit(std::function<void()> job);
  // Waits for the submitted job to finish (runs it here when not threaded)
  // and rethrows what it threw; returns at once when nothing was submitted.
  void result();
  // Submitted and not finished.
  bool busy() const;

 private:
  void loop();
  bool m_threaded;
  mutable std::mutex m_mutex;
  std::condition_variable m_cv;
  std::function<void()> m_job;
  enum class State { idle, submitted, running, done } m_state = State::idle;
  bool m_quit = false;
  std::exception_ptr m_error;
  std::thread m_thread;
};

}  // namespace pilcfd::cfd
