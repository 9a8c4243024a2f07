#include "pilcfd/common/config.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

namespace pilcfd::config {

struct Table::State {
  std::string origin;
  toml::table root;
  std::set<std::string> used;
  std::set<std::string> delegated;  // keys whose whole subtree another reader owns
};

namespace {

const toml::table* as_table(const void* p) { return static_cast<const toml::table*>(p); }
const toml::node* as_node(const void* p) { return static_cast<const toml::node*>(p); }

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

std::string fmt_number(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

void collect_keys(const toml::table& t, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& [k, v] : t) {
    std::string full = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    out.push_back(full);
    if (const auto* child = v.as_table()) {
      collect_keys(*child, full, out);
    } else if (const auto* arr = v.as_array()) {
      for (std::size_t i = 0; i < arr->size(); ++i) {
        if (const auto* ct = (*arr)[i].as_table()) {
          collect_keys(*ct, full + "[" + std::to_string(i) + "]", out);
        }
      }
    }
  }
}

}  // namespace

Table::Table(std::shared_ptr<State> state, const void* table, std::string prefix)
    : m_state(std::move(state)), m_table(table), m_prefix(std::move(prefix)) {}

const std::string& Table::origin() const { return m_state->origin; }

Table Table::load(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw ConfigError(file.string() + ": cannot open file (does it exist and is it readable?)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), file.string());
}

Table Table::parse(std::string_view text, const std::string& origin) {
  auto state = std::make_shared<State>();
  state->origin = origin;
  try {
    state->root = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw ConfigError(origin + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) +
                      ": TOML syntax error: " + std::string(e.description()));
  }
  const void* root = &state->root;
  return Table(std::move(state), root, "");
}

std::string Table::key_path(std::string_view key) const {
  return m_prefix.empty() ? std::string(key) : m_prefix + "." + std::string(key);
}

ConfigError Table::error(std::string_view key, const std::string& what) const {
  return ConfigError(m_state->origin + ": " + key_path(key) + ": " + what);
}

const void* Table::get(std::string_view key) const {
  const toml::node* n = as_table(m_table)->get(key);
  if (n != nullptr) {
    m_state->used.insert(key_path(key));
  }
  return n;
}

const void* Table::require(std::string_view key) const {
  const void* n = get(key);
  if (n == nullptr) {
    throw error(key, "required key is missing");
  }
  return n;
}

bool Table::has(std::string_view key) const { return as_table(m_table)->contains(key); }

void Table::mark_used(std::string_view key) const {
  m_state->used.insert(key_path(key));
  m_state->delegated.insert(key_path(key));
}

double Table::number(std::string_view key, double min, double max) const {
  const toml::node& n = *as_node(require(key));
  double v = 0.0;
  if (auto i = n.value_exact<std::int64_t>()) {
    v = static_cast<double>(*i);
  } else if (auto d = n.value_exact<double>()) {
    v = *d;
  } else {
    throw error(key, "expected a number, found " + type_name(n));
  }
  if (!std::isfinite(v) || v < min || v > max) {
    throw error(key, "value " + fmt_number(v) + " out of range [" + fmt_number(min) + ", " +
                         fmt_number(max) + "]");
  }
  return v;
}

double Table::number_or(std::string_view key, double fallback, double min, double max) const {
  return has(key) ? number(key, min, max) : fallback;
}

std::int64_t Table::integer(std::string_view key, std::int64_t min, std::int64_t max) const {
  const toml::node& n = *as_node(require(key));
  auto i = n.value_exact<std::int64_t>();
  if (!i) {
    throw error(key, "expected an integer, found " + type_name(n));
  }
  if (*i < min || *i > max) {
    throw error(key, "value " + std::to_string(*i) + " out of range [" + std::to_string(min) + ", " +
                         std::to_string(max) + "]");
  }
  return *i;
}

std::int64_t Table::integer_or(std::string_view key, std::int64_t fallback, std::int64_t min,
                               std::int64_t max) const {
  return has(key) ? integer(key, min, max) : fallback;
}

bool Table::boolean(std::string_view key) const {
  const toml::node& n = *as_node(require(key));
  auto b = n.value_exact<bool>();
  if (!b) {
    throw error(key, "expected true or false, found " + type_name(n));
  }
  return *b;
}

bool Table::boolean_or(std::string_view key, bool fallback) const {
  return has(key) ? boolean(key) : fallback;
}

std::string Table::string(std::string_view key) const {
  const toml::node& n = *as_node(require(key));
  auto s = n.value_exact<std::string>();
  if (!s) {
    throw error(key, "expected a string, found " + type_name(n));
  }
  return *s;
}

std::string Table::string_or(std::string_view key, std::string fallback) const {
  return has(key) ? string(key) : fallback;
}

std::string Table::choice(std::string_view key, const std::vector<std::string>& allowed) const {
  std::string s = string(key);
  for (const auto& a : allowed) {
    if (s == a) {
      return s;
    }
  }
  std::string list;
  for (const auto& a : allowed) {
    list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
  }
  throw error(key, "\"" + s + "\" is not one of " + list);
}

std::string Table::choice_or(std::string_view key, std::string fallback,
                             const std::vector<std::string>& allowed) const {
  return has(key) ? choice(key, allowed) : fallback;
}

std::vector<double> Table::numbers(std::string_view key, double min, double max,
                                   std::size_t min_size, std::size_t max_size) const {
  const toml::node& n = *as_node(require(key));
  const auto* arr = n.as_array();
  if (arr == nullptr) {
    throw error(key, "expected an array of numbers, found " + type_name(n));
  }
  if (arr->size() < min_size || arr->size() > max_size) {
    throw error(key, "array has " + std::to_string(arr->size()) + " elements, allowed " +
                         std::to_string(min_size) + " to " + std::to_string(max_size));
  }
  std::vector<double> out;
  out.reserve(arr->size());
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto& e = (*arr)[i];
    double v = 0.0;
    if (auto iv = e.value_exact<std::int64_t>()) {
      v = static_cast<double>(*iv);
    } else if (auto dv = e.value_exact<double>()) {
      v = *dv;
    } else {
      throw error(key, "element " + std::to_string(i) + " is " + type_name(e) + ", expected a number");
    }
    if (!std::isfinite(v) || v < min || v > max) {
      throw error(key, "element " + std::to_string(i) + " = " + fmt_number(v) + " out of range [" +
                           fmt_number(min) + ", " + fmt_number(max) + "]");
    }
    out.push_back(v);
  }
  return out;
}

std::filesystem::path Table::file_path(std::string_view key) const {
  std::filesystem::path p = string(key);
  if (p.is_relative()) {
    p = std::filesystem::path(m_state->origin).parent_path() / p;
  }
  return p;
}

Table Table::table(std::string_view key) const {
  const toml::node& n = *as_node(require(key));
  const auto* t = n.as_table();
  if (t == nullptr) {
    throw error(key, "expected a table ([" + key_path(key) + "]), found " + type_name(n));
  }
  return Table(m_state, t, key_path(key));
}

std::optional<Table> Table::table_opt(std::string_view key) const {
  if (!has(key)) {
    return std::nullopt;
  }
  return table(key);
}

std::vector<Table> Table::tables(std::string_view key) const {
  const toml::node& n = *as_node(require(key));
  const auto* arr = n.as_array();
  if (arr == nullptr || !arr->is_array_of_tables()) {
    throw error(key, "expected an array of tables ([[" + key_path(key) + "]]), found " + type_name(n));
  }
  std::vector<Table> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    std::string element = key_path(key) + "[" + std::to_string(i) + "]";
    m_state->used.insert(element);
    out.push_back(Table(m_state, (*arr)[i].as_table(), element));
  }
  return out;
}

void Table::finish() const {
  std::vector<std::string> keys;
  collect_keys(m_state->root, "", keys);
  std::string unknown;
  for (const auto& k : keys) {
    if (m_state->used.count(k) == 0) {
      // A child of an unknown table is reported through its parent only, and
      // a child of a delegated key is its owner's business.
      bool skip = false;
      for (std::size_t pos = k.find_last_of(".["); pos != std::string::npos && pos > 0;
           pos = k.find_last_of(".[", pos - 1)) {
        std::string parent = k.substr(0, pos);
        if (m_state->used.count(parent) == 0 || m_state->delegated.count(parent) != 0) {
          skip = true;
          break;
        }
      }
      if (!skip) {
        unknown += (unknown.empty() ? "" : ", ") + k;
      }
    }
  }
  if (!unknown.empty()) {
    throw ConfigError(m_state->origin + ": unknown or unused key(s): " + unknown);
  }
}

}  // namespace pilcfd::config
