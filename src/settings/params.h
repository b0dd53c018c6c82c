// Typed, strict access to a TOML table of settings: absent keys take documented defaults, keys
// of the wrong type and keys nobody asked for are InputErrors naming where they came from. A
// Params is the TOML SettingsSource of the settings declarations (settings/settings.h).
#ifndef BASEREACT_SETTINGS_PARAMS_H_
#define BASEREACT_SETTINGS_PARAMS_H_

#include <any>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "settings/settings.h"

namespace basereact {

// The non-empty items of a comma-separated list ("a,b,,c" -> a, b, c).
std::vector<std::string> SplitList(const std::string& text);

class Params : public SettingsSource {
 public:
  // `table` may be null (every key absent). `context` prefixes messages, e.g.
  // "scenarios/example1.toml: [planners.unoptimized]".
  Params(const toml::table* table, std::string context);

  // SettingsSource: the key must be present.
  bool Has(const std::string& key) const override;
  double Number(const std::string& key) override { return Number(key, 0); }
  long Integer(const std::string& key) override { return Integer(key, 0); }
  bool Bool(const std::string& key) override { return Bool(key, false); }
  std::string String(const std::string& key) override { return String(key, ""); }
  std::vector<double> Numbers(const std::string& key) override { return Numbers(key, {}); }
  std::vector<long> Integers(const std::string& key) override { return Integers(key, {}); }
  std::unique_ptr<SettingsSource> Table(const std::string& key) override;
  void Accept(const std::string& key) override { used_.insert(key); }

  // With a fallback for an absent key.
  double Number(const std::string& key, double fallback);  // integer or float
  long Integer(const std::string& key, long fallback);
  bool Bool(const std::string& key, bool fallback);
  std::string String(const std::string& key, const std::string& fallback);
  std::vector<double> Numbers(const std::string& key, const std::vector<double>& fallback);
  std::vector<long> Integers(const std::string& key, const std::vector<long>& fallback);
  // A sub-table (null when absent); error when `key` is not a table.
  const toml::table* TomlTable(const std::string& key);

  // Throws InputError listing keys of the table that no getter asked for.
  void Finish() const override;

  const std::string& context() const override { return context_; }

 private:
  const toml::node* Get(const std::string& key);
  const toml::table* table_;
  std::string context_;
  std::set<std::string> used_;
};

// Parses `table` (null: every key absent) against a settings declaration; `context` prefixes
// messages. Returns the declaration's settings struct.
std::any ParseSettings(const SettingsSchema& schema, const toml::table* table,
                       const std::string& context);

}  // namespace basereact

#endif  // BASEREACT_SETTINGS_PARAMS_H_
