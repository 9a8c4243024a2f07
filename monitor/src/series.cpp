#include "pilcfd/monitor/series.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

namespace pilcfd::monitor {

void SeriesTable::add_row(double x) {
  if (m_x.size() == m_capacity) {
    m_x.pop_front();
    for (auto& c : m_columns) c.pop_front();
  }
  m_x.push_back(x);
  ++m_total;
  for (auto& c : m_columns) c.emplace_back();
}

void SeriesTable::set(const std::string& name, std::optional<double> value) {
  if (m_x.empty()) {
    return;
  }
  auto it = std::find(m_names.begin(), m_names.end(), name);
  if (it == m_names.end()) {
    m_names.push_back(name);
    m_columns.emplace_back(m_x.size());
    it = m_names.end() - 1;
  }
  m_columns[static_cast<std::size_t>(it - m_names.begin())].back() = value;
}

const std::deque<std::optional<double>>* SeriesTable::column(const std::string& name) const {
  auto it = std::find(m_names.begin(), m_names.end(), name);
  return it == m_names.end() ? nullptr : &m_columns[static_cast<std::size_t>(it - m_names.begin())];
}

nlohmann::json SeriesTable::to_json(std::uint64_t from) const {
  const std::uint64_t first_kept = m_total - m_x.size();
  const std::uint64_t first = std::clamp(from, first_kept, m_total);
  const auto skip = static_cast<std::ptrdiff_t>(first - first_kept);
  nlohmann::json j;
  j["first"] = first;
  j["next"] = m_total;
  j["x"] = std::vector<double>(m_x.begin() + skip, m_x.end());
  j["order"] = m_names;
  j["columns"] = nlohmann::json::object();
  for (std::size_t i = 0; i < m_names.size(); ++i) {
    auto& col = j["columns"][m_names[i]] = nlohmann::json::array();
    for (auto it = m_columns[i].begin() + skip; it != m_columns[i].end(); ++it) {
      col.push_back(*it ? nlohmann::json(**it) : nlohmann::json(nullptr));
    }
  }
  return j;
}

}  // namespace pilcfd::monitor
