#include "fdm/core/table.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace pilcfd::fdm {

namespace {

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(8);
  os << v;
  return os.str();
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    // Trim blanks and a trailing carriage return.
    const auto first = cell.find_first_not_of(" \t\r");
    const auto last = cell.find_last_not_of(" \t\r");
    cells.push_back(first == std::string::npos ? std::string() : cell.substr(first, last - first + 1));
  }
  if (!line.empty() && line.back() == ',') {
    cells.emplace_back();
  }
  return cells;
}

}  // namespace

Axis::Axis(std::vector<double> values, const std::string& what) : m_values(std::move(values)) {
  if (m_values.size() < 2) {
    throw TableError(what + ": an axis needs at least 2 points, found " +
                     std::to_string(m_values.size()));
  }
  for (std::size_t i = 1; i < m_values.size(); ++i) {
    if (!(m_values[i] > m_values[i - 1])) {
      throw TableError(what + ": axis must be strictly increasing, but entry " + std::to_string(i + 1) +
                       " (" + fmt(m_values[i]) + ") follows " + fmt(m_values[i - 1]));
    }
  }
  const double step = (m_values.back() - m_values.front()) / static_cast<double>(m_values.size() - 1);
  m_uniform = true;
  for (std::size_t i = 1; i < m_values.size(); ++i) {
    if (std::abs((m_values[i] - m_values[i - 1]) - step) > 1e-9 * std::max(1.0, std::abs(step))) {
      m_uniform = false;
      break;
    }
  }
  m_inv_step = 1.0 / step;
}

bool Axis::locate(double x, std::size_t& i, double& t) const {
  const std::size_t n = m_values.size();
  if (!(x > m_values.front())) {  // also catches NaN: clamps to the first point
    i = 0;
    t = 0.0;
    return !(x == m_values.front());
  }
  if (x >= m_values.back()) {
    i = n - 2;
    t = 1.0;
    return x > m_values.back();
  }
  if (m_uniform) {
    i = std::min(static_cast<std::size_t>((x - m_values.front()) * m_inv_step), n - 2);
  } else {
    const auto it = std::upper_bound(m_values.begin(), m_values.end(), x);
    i = static_cast<std::size_t>(it - m_values.begin()) - 1;
  }
  t = (x - m_values[i]) / (m_values[i + 1] - m_values[i]);
  return false;
}

Table1D::Table1D(std::vector<double> x, std::vector<double> y, const std::string& what, std::string name)
    : m_x(std::move(x), what), m_y(std::move(y)), m_name(name.empty() ? what : std::move(name)) {
  if (m_y.size() != m_x.size()) {
    throw TableError(what + ": " + std::to_string(m_x.size()) + " axis points but " +
                     std::to_string(m_y.size()) + " values");
  }
}

double Table1D::operator()(double x) const {
  std::size_t i = 0;
  double t = 0.0;
  if (m_x.locate(x, i, t)) {
    ++m_range_queries;
  }
  return m_y[i] + t * (m_y[i + 1] - m_y[i]);
}

Table2D::Table2D(std::vector<double> x, std::vector<double> y, std::vector<double> values,
                 const std::string& what, std::string name)
    : m_x(std::move(x), what + " (row axis)"), m_y(std::move(y), what + " (column axis)"),
      m_v(std::move(values)), m_name(name.empty() ? what : std::move(name)) {
  if (m_v.size() != m_x.size() * m_y.size()) {
    throw TableError(what + ": expected " + std::to_string(m_x.size() * m_y.size()) +
                     " values, found " + std::to_string(m_v.size()));
  }
}

double Table2D::operator()(double x, double y) const {
  std::size_t i = 0;
  std::size_t j = 0;
  double tx = 0.0;
  double ty = 0.0;
  const bool outside_x = m_x.locate(x, i, tx);
  const bool outside_y = m_y.locate(y, j, ty);
  if (outside_x || outside_y) {
    ++m_range_queries;
  }
  const std::size_t ny = m_y.size();
  const double* r0 = &m_v[i * ny + j];
  const double* r1 = r0 + ny;
  const double a = r0[0] + ty * (r0[1] - r0[0]);
  const double b = r1[0] + ty * (r1[1] - r1[0]);
  return a + tx * (b - a);
}

std::size_t CsvData::column(const std::string& name) const {
  for (std::size_t k = 0; k < header.size(); ++k) {
    if (header[k] == name) {
      return k;
    }
  }
  std::string list;
  for (const auto& h : header) {
    list += (list.empty() ? "" : ", ") + h;
  }
  throw TableError(file.string() + ": no column \"" + name + "\" (header has: " + list + ")");
}

std::vector<double> CsvData::column_values(const std::string& name) const {
  const std::size_t k = column(name);
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& r : rows) {
    out.push_back(r[k]);
  }
  return out;
}

CsvData read_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw TableError(file.string() + ": cannot open table file (does it exist and is it readable?)");
  }
  CsvData csv;
  csv.file = file;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      continue;  // blank lines (a trailing newline) carry nothing
    }
    auto cells = split_csv_line(line);
    if (csv.header.empty()) {
      csv.header = std::move(cells);
      continue;
    }
    if (cells.size() != csv.header.size()) {
      throw TableError(file.string() + ": row " + std::to_string(line_no) + " has " +
                       std::to_string(cells.size()) + " cells, the header has " +
                       std::to_string(csv.header.size()));
    }
    std::vector<double> row;
    row.reserve(cells.size());
    for (std::size_t k = 0; k < cells.size(); ++k) {
      std::size_t used = 0;
      double v = 0.0;
      bool ok = !cells[k].empty();
      if (ok) {
        try {
          v = std::stod(cells[k], &used);
        } catch (const std::exception&) {
          ok = false;
        }
      }
      if (!ok || used != cells[k].size() || !std::isfinite(v)) {
        throw TableError(file.string() + ": row " + std::to_string(line_no) + ", column \"" +
                         csv.header[k] + "\": \"" + cells[k] + "\" is not a finite number");
      }
      row.push_back(v);
    }
    csv.rows.push_back(std::move(row));
  }
  if (csv.header.empty() || csv.rows.size() < 2) {
    throw TableError(file.string() + ": a table needs a header and at least 2 rows of numbers");
  }
  return csv;
}

Table1D table_from_columns(const CsvData& csv, const std::string& x_column,
                           const std::string& y_column) {
  return Table1D(csv.column_values(x_column), csv.column_values(y_column),
                 csv.file.string() + ": column " + x_column, csv.file.filename().string());
}

namespace {

Table2D grid_with_axis(const CsvData& csv, const std::vector<double>& column_axis) {
  const std::size_t ny = csv.header.size() - 1;
  if (column_axis.size() != ny) {
    throw TableError(csv.file.string() + ": expected " + std::to_string(column_axis.size()) +
                     " value columns after the row axis, found " + std::to_string(ny));
  }
  std::vector<double> x;
  std::vector<double> v;
  for (const auto& r : csv.rows) {
    x.push_back(r[0]);
    v.insert(v.end(), r.begin() + 1, r.end());
  }
  return Table2D(std::move(x), column_axis, std::move(v),
                 csv.file.string() + ": column " + csv.header[0], csv.file.filename().string());
}

}  // namespace

Table2D table_from_grid(const CsvData& csv) {
  std::vector<double> y;
  for (std::size_t k = 1; k < csv.header.size(); ++k) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(csv.header[k], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != csv.header[k].size()) {
      throw TableError(csv.file.string() + ": header cell " + std::to_string(k + 1) + " (\"" +
                       csv.header[k] + "\") must be a column-axis number");
    }
    y.push_back(v);
  }
  return grid_with_axis(csv, y);
}

Table2D table_from_grid(const CsvData& csv, const std::vector<double>& column_axis) {
  return grid_with_axis(csv, column_axis);
}

}  // namespace pilcfd::fdm
