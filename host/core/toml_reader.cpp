#include "host/core/toml_reader.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "host/core/error.hpp"

namespace cf {

const toml::table& StrictTable::empty() {
  static const toml::table e;
  return e;
}

StrictTable::StrictTable(const toml::table& t, std::string file, std::string prefix)
    : t_(&t), file_(std::move(file)), prefix_(std::move(prefix)) {}

std::string StrictTable::where(const std::string& key) const {
  std::string dotted = prefix_.empty() ? key : prefix_ + "." + key;
  const toml::node* n = t_->get(key);
  long line = n ? static_cast<long>(n->source().begin.line) : 0;
  if (line <= 0) line = static_cast<long>(t_->source().begin.line);
  return file_ + (line > 0 ? ":" + std::to_string(line) : "") + ": " + dotted;
}

bool StrictTable::has(const std::string& key) const { return t_->contains(key); }

namespace {
template <class T>
void check_value(const StrictTable& st, const std::string& key, const T& v,
                 const std::function<std::string(T)>& check) {
  if (!check) return;
  std::string msg = check(v);
  if (!msg.empty()) {
    std::ostringstream os;
    os << v;
    throw UsageError(st.where(key) + ": " + msg + ", got " + os.str());
  }
}
}  // namespace

void StrictTable::get(const std::string& key, double& out, const std::function<std::string(double)>& check) {
  const toml::node* n = t_->get(key);
  if (!n) return;
  used_.insert(key);
  if (auto d = n->value_exact<double>()) {
    out = *d;
  } else if (auto i = n->value_exact<int64_t>()) {
    out = static_cast<double>(*i);
  } else {
    throw UsageError(where(key) + ": expected a number");
  }
  check_value(*this, key, out, check);
}

void StrictTable::get(const std::string& key, long long& out, const std::function<std::string(long long)>& check) {
  const toml::node* n = t_->get(key);
  if (!n) return;
  used_.insert(key);
  auto i = n->value_exact<int64_t>();
  if (!i) throw UsageError(where(key) + ": expected an integer");
  out = *i;
  check_value(*this, key, out, check);
}

void StrictTable::get(const std::string& key, int& out, const std::function<std::string(long long)>& check) {
  long long v = out;
  get(key, v, check);
  if (v < INT32_MIN || v > INT32_MAX) throw UsageError(where(key) + ": integer out of range");
  out = static_cast<int>(v);
}

void StrictTable::get(const std::string& key, bool& out) {
  const toml::node* n = t_->get(key);
  if (!n) return;
  used_.insert(key);
  auto b = n->value_exact<bool>();
  if (!b) throw UsageError(where(key) + ": expected true or false");
  out = *b;
}

void StrictTable::get(const std::string& key, std::string& out, const std::vector<std::string>& allowed) {
  const toml::node* n = t_->get(key);
  if (!n) return;
  used_.insert(key);
  auto s = n->value_exact<std::string>();
  if (!s) throw UsageError(where(key) + ": expected a string");
  if (!allowed.empty()) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || (a == *s);
    if (!ok) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw UsageError(where(key) + ": '" + *s + "' is not one of: " + list);
    }
  }
  out = *s;
}

void StrictTable::get(const std::string& key, std::vector<double>& out,
                      const std::function<std::string(double)>& check) {
  const toml::node* n = t_->get(key);
  if (!n) return;
  used_.insert(key);
  const toml::array* arr = n->as_array();
  if (!arr) throw UsageError(where(key) + ": expected an array of numbers");
  std::vector<double> v;
  for (const auto& el : *arr) {
    if (auto d = el.value_exact<double>())
      v.push_back(*d);
    else if (auto i = el.value_exact<int64_t>())
      v.push_back(static_cast<double>(*i));
    else
      throw UsageError(where(key) + ": expected an array of numbers");
    check_value(*this, key, v.back(), check);
  }
  out = std::move(v);
}

void StrictTable::get(const std::string& key, std::vector<long long>& out,
                      const std::function<std::string(long long)>& check) {
  const toml::node* n = t_->get(key);
  if (!n) return;
  used_.insert(key);
  const toml::array* arr = n->as_array();
  if (!arr) throw UsageError(where(key) + ": expected an array of integers");
  std::vector<long long> v;
  for (const auto& el : *arr) {
    auto i = el.value_exact<int64_t>();
    if (!i) throw UsageError(where(key) + ": expected an array of integers");
    v.push_back(*i);
    check_value(*this, key, v.back(), check);
  }
  out = std::move(v);
}

void StrictTable::get(const std::string& key, std::vector<std::string>& out) {
  const toml::node* n = t_->get(key);
  if (!n) return;
  used_.insert(key);
  const toml::array* arr = n->as_array();
  if (!arr) throw UsageError(where(key) + ": expected an array of strings");
  std::vector<std::string> v;
  for (const auto& el : *arr) {
    auto s = el.value_exact<std::string>();
    if (!s) throw UsageError(where(key) + ": expected an array of strings");
    v.push_back(*s);
  }
  out = std::move(v);
}

StrictTable StrictTable::sub(const std::string& key) {
  const toml::node* n = t_->get(key);
  std::string dotted = prefix_.empty() ? key : prefix_ + "." + key;
  if (!n) return StrictTable(empty(), file_, dotted);
  used_.insert(key);
  const toml::table* t = n->as_table();
  if (!t) throw UsageError(where(key) + ": expected a table [" + dotted + "]");
  return StrictTable(*t, file_, dotted);
}

void StrictTable::finish() const {
  for (const auto& [k, v] : *t_) {
    std::string key(k.str());
    if (!used_.count(key)) {
      throw UsageError(where(key) +
                       ": unknown key (check its spelling; `cortexfold <command> --help` and "
                       "docs/configuration.md list the keys)");
    }
  }
}

toml::table parse_toml_string(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw UsageError(name + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) + ": " +
                     std::string(e.description()));
  }
}

}  // namespace cf
