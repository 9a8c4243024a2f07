#include "pilcfd/monitor/progress.hpp"

namespace pilcfd::monitor {

namespace {
std::optional<double> slope(const std::pair<std::int64_t, std::int64_t>& a,
                            const std::pair<std::int64_t, std::int64_t>& b) {
  if (b.first <= a.first) {
    return std::nullopt;
  }
  return static_cast<double>(b.second - a.second) / static_cast<double>(b.first - a.first);
}
}  // namespace

void ProgressWindow::record(std::int64_t receive_ns, std::int64_t value_ns) {
  if (m_run_count > 0 && value_ns < m_last.second) {
    m_run_count = 0;  // the source went back in sim time: a new run
    m_recent.clear();
  }
  if (m_run_count == 0) {
    m_first = {receive_ns, value_ns};
  }
  m_last = {receive_ns, value_ns};
  ++m_run_count;
  ++m_count;
  m_recent.emplace_back(receive_ns, value_ns);
}

void ProgressWindow::expire(std::int64_t now_ns) {
  while (!m_recent.empty() && m_recent.front().first < now_ns - m_window_ns) {
    m_recent.pop_front();
  }
}

std::optional<double> ProgressWindow::rate_hz(std::int64_t now_ns) {
  expire(now_ns);
  if (m_recent.size() < 2) {
    return std::nullopt;
  }
  auto dt_ns = m_recent.back().first - m_recent.front().first;
  if (dt_ns <= 0) {
    return std::nullopt;
  }
  return static_cast<double>(m_recent.size() - 1) * 1e9 / static_cast<double>(dt_ns);
}

std::optional<double> ProgressWindow::recent_progress(std::int64_t now_ns) {
  expire(now_ns);
  if (m_recent.size() < 2) {
    return std::nullopt;
  }
  return slope(m_recent.front(), m_recent.back());
}

std::optional<double> ProgressWindow::run_progress() const {
  return m_run_count < 2 ? std::nullopt : slope(m_first, m_last);
}

std::optional<double> ProgressWindow::run_rate_hz() const {
  if (m_run_count < 2 || m_last.first <= m_first.first) {
    return std::nullopt;
  }
  return static_cast<double>(m_run_count - 1) * 1e9 / static_cast<double>(m_last.first - m_first.first);
}

std::optional<std::int64_t> ProgressWindow::last_receive_ns() const {
  return m_count == 0 ? std::nullopt : std::optional<std::int64_t>(m_last.first);
}

}  // namespace pilcfd::monitor
