#pragma once
// Strict access to TOML configuration (scenarios, aircraft, mappings).
//
// Every read names its key and its allowed range; a missing key, a wrong type
// or a value out of range throws ConfigError whose message names the file,
// the full dotted key and what is allowed. After reading, finish() refuses
// every key that was never read (unknown or unused keys are errors: a setting
// that silently does nothing is worse than one that aborts).
//
// Child tables share the parent's record of read keys, so one finish() on the
// root covers the whole file.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pilcfd::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Table {
 public:
  // Parses a file; a missing file or a syntax error throws ConfigError with
  // the file name (and line and column for syntax errors).
  static Table load(const std::filesystem::path& file);
  // Parses TOML text; `origin` names it in messages.
  static Table parse(std::string_view text, const std::string& origin);

  const std::string& origin() const;
  // The full dotted key of `key` in this table ("cfd.grid.core_spacing_ft").
  std::string key_path(std::string_view key) const;
  bool has(std::string_view key) const;

  double number(std::string_view key, double min, double max) const;
  double number_or(std::string_view key, double fallback, double min, double max) const;
  std::int64_t integer(std::string_view key, std::int64_t min, std::int64_t max) const;
  std::int64_t integer_or(std::string_view key, std::int64_t fallback, std::int64_t min,
                          std::int64_t max) const;
  bool boolean(std::string_view key) const;
  bool boolean_or(std::string_view key, bool fallback) const;
  std::string string(std::string_view key) const;
  std::string string_or(std::string_view key, std::string fallback) const;
  // A string that must be one of `allowed`.
  std::string choice(std::string_view key, const std::vector<std::string>& allowed) const;
  std::string choice_or(std::string_view key, std::string fallback,
                        const std::vector<std::string>& allowed) const;
  // An array of numbers, each within [min, max]; size within [min_size, max_size].
  std::vector<double> numbers(std::string_view key, double min, double max,
                              std::size_t min_size = 1, std::size_t max_size = 1u << 20) const;
  // A path relative to the directory of the file that holds it.
  std::filesystem::path file_path(std::string_view key) const;

  Table table(std::string_view key) const;
  std::optional<Table> table_opt(std::string_view key) const;
  // An array of tables ([[key]] in TOML).
  std::vector<Table> tables(std::string_view key) const;

  // Marks a key and everything under it as handled elsewhere (a section
  // another program reads strictly itself).
  void mark_used(std::string_view key) const;
  // Throws ConfigError listing every key in the whole file never read.
  void finish() const;

  // Builds a ConfigError for `key` with the standard "file: key: what" form,
  // for checks that span several keys.
  ConfigError error(std::string_view key, const std::string& what) const;

 private:
  struct State;  // holds the parsed document; toml++ stays out of this header
  Table(std::shared_ptr<State> state, const void* table, std::string prefix);
  const void* get(std::string_view key) const;
  const void* require(std::string_view key) const;

  std::shared_ptr<State> m_state;
  const void* m_table;  // const toml::table*
  std::string m_prefix;
};

}  // namespace pilcfd::config
