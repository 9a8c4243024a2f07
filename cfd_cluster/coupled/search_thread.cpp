#include "coupled/search_thread.hpp"

#include <stdexcept>

namespace pilcfd::cfd {

SearchThread::SearchThread(bool threaded) : m_threaded(threaded) {
  if (m_threaded) m_thread = std::thread([this] { loop(); });
}

SearchThread::~SearchThread() {
  if (!m_threaded) return;
  {
    std::lock_guard<std::mutex> lock(m_mutex);
    m_quit = true;
  }
  m_cv.notify_all();
  m_thread.join();
}

void SearchThread::submit(std::function<void()> job) {
  std::lock_guard<std::mutex> lock(m_mutex);
  if (m_state != State::idle) throw std::logic_error("SearchThread: the last job was not collected by result()");
  m_job = std::move(job);
  m_state = State::submitted;
  m_cv.notify_all();
}

void SearchThread::result() {
  std::unique_lock<std::mutex> lock(m_mutex);
  if (m_state == State::idle) return;
  if (!m_threaded) {
    std::function<void()> job = std::move(m_job);
    m_state = State::idle;
    lock.unlock();
    job();
    return;
  }
  m_cv.wait(lock, [this] { return m_state == State::done; });
  m_state = State::idle;
  if (m_error) {
    std::exception_ptr e = m_error;
    m_error = nullptr;
    std::rethrow_exception(e);
  }
}

bool SearchThread::busy() const {
  std::lock_guard<std::mutex> lock(m_mutex);
  return m_state == State::submitted || m_state == State::running;
}

void SearchThread::loop() {
  std::unique_lock<std::mutex> lock(m_mutex);
  for (;;) {
    m_cv.wait(lock, [this] { return m_quit || m_state == State::submitted; });
    if (m_quit) return;
    m_state = State::running;
    std::function<void()> job = std::move(m_job);
    lock.unlock();
    std::exception_ptr error;
    try {
      job();
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    m_error = error;
    m_state = State::done;
    m_cv.notify_all();
  }
}

}  // namespace pilcfd::cfd
