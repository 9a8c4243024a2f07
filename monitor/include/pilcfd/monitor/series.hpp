#pragma once
// Time histories for the dashboard: a table of rows (x, then one value per
// column), the newest `capacity` rows kept. Columns may appear while the run
// goes on (a process whose Telemetry starts late): earlier rows hold no value
// there (null in JSON, a gap in the plot). Rows are numbered from 0 over the
// run, so a client that polls asks only for the rows it lacks (x may go back,
// e.g. sim time after a reset, so x cannot serve as the cursor).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace pilcfd::monitor {

class SeriesTable {
 public:
  explicit SeriesTable(std::size_t capacity) : m_capacity(capacity) {}
  // Starts a row at `x`; the columns not set before the next row stay empty.
  void add_row(double x);
  void set(const std::string& column, std::optional<double> value);
  std::size_t rows() const { return m_x.size(); }
  const std::deque<double>& x() const { return m_x; }
  // The column's values, or nullptr for an unknown column.
  const std::deque<std::optional<double>>* column(const std::string& name) const;
  // Rows numbered `from` and later that are still kept:
  // {"first": number of the first row sent, "next": number of the next row to come,
  //  "x": [...], "order": [column names in order of appearance],
  //  "columns": {"name": [..., null, ...]}}.
  nlohmann::json to_json(std::uint64_t from = 0) const;
  std::uint64_t total_rows() const { return m_total; }

 private:
  std::size_t m_capacity;
  std::uint64_t m_total = 0;
  std::deque<double> m_x;
  std::vector<std::string> m_names;
  std::vector<std::deque<std::optional<double>>> m_columns;
};

}  // namespace pilcfd::monitor
