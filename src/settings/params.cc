#include "settings/params.h"

#include <fmt/format.h>

#include <cmath>

#include "sys/errors.h"

namespace basereact {

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::string item;
  for (char c : text + ",") {
    if (c != ',') {
      item += c;
    } else if (!item.empty()) {
      out.push_back(item);
      item.clear();
    }
  }
  return out;
}

Params::Params(const toml::table* table, std::string context)
    : table_(table), context_(std::move(context)) {}

const toml::node* Params::Get(const std::string& key) {
  used_.insert(key);
  if (!table_) return nullptr;
  return table_->get(key);
}

bool Params::Has(const std::string& key) const { return table_ && table_->contains(key); }

double Params::Number(const std::string& key, double fallback) {
  const toml::node* n = Get(key);
  if (!n) return fallback;
  if (auto v = n->value<double>()) {  // toml++ converts integers too
    if (!std::isfinite(*v)) Fail(key, fmt::format("must be a finite number, not {}", *v));
    return *v;
  }
  Fail(key, "expected a number");
}

long Params::Integer(const std::string& key, long fallback) {
  const toml::node* n = Get(key);
  if (!n) return fallback;
  if (n->is_integer()) return static_cast<long>(n->as_integer()->get());
  Fail(key, "expected an integer");
}

bool Params::Bool(const std::string& key, bool fallback) {
  const toml::node* n = Get(key);
  if (!n) return fallback;
  if (n->is_boolean()) return n->as_boolean()->get();
  Fail(key, "expected true or false");
}

std::string Params::String(const std::string& key, const std::string& fallback) {
  const toml::node* n = Get(key);
  if (!n) return fallback;
  if (n->is_string()) return n->as_string()->get();
  Fail(key, "expected a string");
}

std::vector<double> Params::Numbers(const std::string& key, const std::vector<double>& fallback) {
  const toml::node* n = Get(key);
  if (!n) return fallback;
  const toml::array* a = n->as_array();
  if (!a) Fail(key, "expected an array of numbers");
  std::vector<double> out;
  for (const toml::node& e : *a) {
    auto v = e.value<double>();
    if (!v) Fail(key, "expected an array of numbers");
    if (!std::isfinite(*v)) Fail(key, fmt::format("must hold finite numbers, not {}", *v));
    out.push_back(*v);
  }
  return out;
}

std::vector<long> Params::Integers(const std::string& key, const std::vector<long>& fallback) {
  const toml::node* n = Get(key);
  if (!n) return fallback;
  const toml::array* a = n->as_array();
  if (!a) Fail(key, "expected an array of integers");
  std::vector<long> out;
  for (const toml::node& e : *a) {
    if (!e.is_integer()) Fail(key, "expected an array of integers");
    out.push_back(static_cast<long>(e.as_integer()->get()));
  }
  return out;
}

std::unique_ptr<SettingsSource> Params::Table(const std::string& key) {
  return std::make_unique<Params>(TomlTable(key), context_ + " " + key);
}

const toml::table* Params::TomlTable(const std::string& key) {
  const toml::node* n = Get(key);
  if (!n) return nullptr;
  if (!n->is_table()) Fail(key, "expected a table");
  return n->as_table();
}

void Params::Finish() const {
  if (!table_) return;
  std::string unknown;
  for (const auto& [key, value] : *table_) {
    if (!used_.count(std::string(key.str()))) {
      unknown += (unknown.empty() ? "'" : ", '") + std::string(key.str()) + "'";
    }
  }
  if (!unknown.empty()) throw InputError(context_ + ": unknown key " + unknown);
}

std::any ParseSettings(const SettingsSchema& schema, const toml::table* table,
                       const std::string& context) {
  Params params(table, context);
  return schema.Parse(params);
}

}  // namespace basereact
