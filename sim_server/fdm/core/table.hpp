#pragma once
// Look-up tables of the flight model and the CSV reader that fills them.
//
// Every axis must be strictly increasing; every lookup clamps to the end
// points (no extrapolation: outside the data the nearest edge value is used,
// as GENHEL's table routines do) and interpolates linearly (1-D) or
// bilinearly (2-D). Uniformly spaced axes are detected once at construction
// and looked up by index arithmetic, the others by bisection.
//
// A clamped lookup is never silent: each table counts the lookups that fell
// outside its axes (below the first point, above the last, or NaN) in a
// mutable counter beside the data. The counter is a diagnostic only: the
// value returned does not depend on it, so a model's step stays a pure
// function of its state and inputs. It is not thread-safe; a table belongs
// to one model and a model is stepped by one thread at a time (copies of a
// table, as in a copy of a model, count on their own). What a table must
// span and the bounds of its entries come from the aircraft folder's
// description (data/uh60a/tables.toml, checked in aircraft_config.cpp).
//
// A table that cannot be used (missing file, a cell that is not a number, a
// row with the wrong number of cells, a non-increasing axis) throws
// TableError naming the file, the row (1-based line number) and the column.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace pilcfd::fdm {

class TableError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A strictly increasing axis with the index search used by both table kinds.
class Axis {
 public:
  Axis() = default;
  // `what` names the axis in messages ("file.csv: column alpha_deg").
  Axis(std::vector<double> values, const std::string& what);
  std::size_t size() const { return m_values.size(); }
  double operator[](std::size_t i) const { return m_values[i]; }
  const std::vector<double>& values() const { return m_values; }
  // Interval index i and weight t in [0, 1] with x ~ (1-t) v[i] + t v[i+1],
  // clamped at both ends. Returns true when x lies outside the axis (below
  // the first point, above the last, or NaN) and was clamped.
  bool locate(double x, std::size_t& i, double& t) const;

 private:
  std::vector<double> m_values;
  bool m_uniform = false;
  double m_inv_step = 0.0;
};

// Lookups outside a table's axes, per table name (the file name for tables
// read from CSV), summed over every table of that name.
using TableRangeQueries = std::map<std::string, std::uint64_t>;

class Table1D {
 public:
  Table1D() = default;
  // `what` names the table in messages; `name` in the range-query counts
  // (defaults to `what`).
  Table1D(std::vector<double> x, std::vector<double> y, const std::string& what, std::string name = {});
  double operator()(double x) const;
  const Axis& axis() const { return m_x; }
  const std::vector<double>& values() const { return m_y; }
  const std::string& name() const { return m_name; }
  // Lookups so far outside the axis (clamped).
  std::uint64_t range_queries() const { return m_range_queries; }
  // Adds this table's count under its name.
  void count_range_queries(TableRangeQueries& out) const { out[m_name] += m_range_queries; }

 private:
  Axis m_x;
  std::vector<double> m_y;
  std::string m_name;
  mutable std::uint64_t m_range_queries = 0;  // a diagnostic beside the data (see the top of this file)
};

class Table2D {
 public:
  Table2D() = default;
  // values[i * y.size() + j] belongs to (x[i], y[j]).
  Table2D(std::vector<double> x, std::vector<double> y, std::vector<double> values,
          const std::string& what, std::string name = {});
  double operator()(double x, double y) const;
  const Axis& x_axis() const { return m_x; }
  const Axis& y_axis() const { return m_y; }
  const std::vector<double>& values() const { return m_v; }
  const std::string& name() const { return m_name; }
  // Lookups so far outside either axis (clamped).
  std::uint64_t range_queries() const { return m_range_queries; }
  void count_range_queries(TableRangeQueries& out) const { out[m_name] += m_range_queries; }

 private:
  Axis m_x;
  Axis m_y;
  std::vector<double> m_v;
  std::string m_name;
  mutable std::uint64_t m_range_queries = 0;  // a diagnostic beside the data (see the top of this file)
};

// A numeric CSV file: one header line, then rows of numbers.
struct CsvData {
  std::filesystem::path file;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;  // rows[k] came from line k + 2
  // Index of a header column; throws TableError naming the file if absent.
  std::size_t column(const std::string& name) const;
  std::vector<double> column_values(const std::string& name) const;
};

// Reads and checks the shape of a CSV file (every row as long as the header,
// every cell a finite number).
CsvData read_csv(const std::filesystem::path& file);

// A 1-D table from two named columns; the x column must be strictly increasing.
// Tables built from a CSV file are named by the file's name ("stabilator.csv").
Table1D table_from_columns(const CsvData& csv, const std::string& x_column,
                           const std::string& y_column);

// A 2-D table whose first column is the row axis and whose remaining header
// cells are the column axis values (the C81 layout: "mach\alpha_deg,-32,...").
Table2D table_from_grid(const CsvData& csv);

// A 2-D table whose first column is the row axis and whose other columns
// belong to the given column-axis values (for headers that are names, e.g.
// "k_at_a1s_m6deg"): the number of columns must match.
Table2D table_from_grid(const CsvData& csv, const std::vector<double>& column_axis);

}  // namespace pilcfd::fdm
