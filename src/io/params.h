// Typed, strict access to a TOML table of settings: absent keys take documented defaults, keys
// of the wrong type and keys nobody asked for are InputErrors naming where they came from.
#ifndef BASEREACT_IO_PARAMS_H_
#define BASEREACT_IO_PARAMS_H_

#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace basereact {

// The non-empty items of a comma-separated list ("a,b,,c" -> a, b, c).
std::vector<std::string> SplitList(const std::string& text);

class Params {
 public:
  // `table` may be null (every key absent). `context` prefixes messages, e.g.
  // "scenarios/example1.toml: [planners.unoptimized]".
  Params(const toml::table* table, std::string context);

  bool Has(const std::string& key) const;
  double Number(const std::string& key, double fallback);  // integer or float
  long Integer(const std::string& key, long fallback);
  bool Bool(const std::string& key, bool fallback);
  std::string String(const std::string& key, const std::string& fallback);
  std::vector<double> Numbers(const std::string& key, const std::vector<double>& fallback);
  std::vector<long> Integers(const std::string& key, const std::vector<long>& fallback);
  // A sub-table (null when absent); error when `key` is not a table.
  const toml::table* Table(const std::string& key);

  // Throws InputError listing keys of the table that no getter asked for.
  void Finish() const;

  const std::string& context() const { return context_; }
  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const;

 private:
  const toml::node* Get(const std::string& key);
  const toml::table* table_;
  std::string context_;
  std::set<std::string> used_;
};

}  // namespace basereact

#endif  // BASEREACT_IO_PARAMS_H_
