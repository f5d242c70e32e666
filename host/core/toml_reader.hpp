#pragma once
// Strict reading of TOML configuration tables (toml++). Every key a table holds must be read
// by the code; unknown keys, wrong types and out-of-range values throw UsageError naming the
// file, line and dotted key ("run.toml:12: model.mu_cortex: must be > 0, got -1"), so a typo in
// a hand-edited config is never silently ignored.
#include <toml++/toml.h>

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace cf {

class StrictTable {
 public:
  /// `file` for messages; `prefix` is the dotted path of this table ("" at the root).
  StrictTable(const toml::table& t, std::string file, std::string prefix = "");

  /// Reads an optional value into `out` (left unchanged when absent). Integers are accepted
  /// where doubles are expected. `check` returns an error text ("must be > 0") or "".
  void get(const std::string& key, double& out, const std::function<std::string(double)>& check = {});
  void get(const std::string& key, long long& out, const std::function<std::string(long long)>& check = {});
  void get(const std::string& key, int& out, const std::function<std::string(long long)>& check = {});
  void get(const std::string& key, bool& out);
  void get(const std::string& key, std::string& out, const std::vector<std::string>& allowed = {});
  void get(const std::string& key, std::vector<double>& out, const std::function<std::string(double)>& check = {});
  void get(const std::string& key, std::vector<long long>& out,
           const std::function<std::string(long long)>& check = {});

  void get(const std::string& key, std::vector<std::string>& out);

  bool has(const std::string& key) const;
  /// Marks `key` as read by another reader (finish() accepts it).
  void skip(const std::string& key) { used_.insert(key); }
  /// A sub-table (absent: an empty table). Marks the key as read.
  StrictTable sub(const std::string& key);
  /// Throws UsageError for the first key that no get()/sub() read.
  void finish() const;

  std::string where(const std::string& key) const;  ///< "file:line: prefix.key"

 private:
  const toml::table* t_;
  std::string file_, prefix_;
  std::set<std::string> used_;
  static const toml::table& empty();
};

/// Parses TOML text (for embedded defaults and tests); `name` is used in messages.
toml::table parse_toml_string(const std::string& text, const std::string& name);

}  // namespace cf
