/// \file
/// Settings declared once: every setting of a planner or compensator is one entry of its
/// declaration, with key, type, default (the settings struct's own), range, unit and a one-line
/// doc. Parsing, validation and the error messages come from the declaration, and so do
/// `basereact list --settings` and docs/settings.md. No file format here: a SettingsSource
/// (settings/params.h reads TOML) supplies the values.
///
/// Rules that involve more than one key are attached to the later key and see every key declared
/// before it: a range that depends on another key (DependentRange), a check (Rule), a nested
/// table whose schema depends on another key (Table). Keys are read, range-checked and ruled in
/// declaration order, so the first bad key in that order is the one reported.
#ifndef BASEREACT_SETTINGS_SETTINGS_H_
#define BASEREACT_SETTINGS_SETTINGS_H_

#include <fmt/format.h>

#include <any>
#include <climits>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace basereact {

/// Where settings come from: one table of key = value. Getters are called for present keys only
/// and throw InputError naming the key on a value of the wrong type.
class SettingsSource {
 public:
  virtual ~SettingsSource() = default;
  /// Prefix of messages, e.g. "scenarios/example1.toml: [planners.local]".
  /// \return the prefix (valid for the source's lifetime)
  virtual const std::string& context() const = 0;
  /// Whether the table sets `key`.
  /// \param[in] key  the key
  /// \return true when the table sets it
  virtual bool Has(const std::string& key) const = 0;
  /// The number at `key`: an integer or a finite float (the setting's unit).
  /// \param[in] key  a present key
  /// \return its value
  virtual double Number(const std::string& key) = 0;
  /// The integer at `key`.
  /// \param[in] key  a present key
  /// \return its value
  virtual long Integer(const std::string& key) = 0;
  /// The boolean at `key`.
  /// \param[in] key  a present key
  /// \return its value
  virtual bool Bool(const std::string& key) = 0;
  /// The string at `key`.
  /// \param[in] key  a present key
  /// \return its value
  virtual std::string String(const std::string& key) = 0;
  /// The array of numbers at `key` (any length).
  /// \param[in] key  a present key
  /// \return its values, in order
  virtual std::vector<double> Numbers(const std::string& key) = 0;
  /// The array of integers at `key` (any length).
  /// \param[in] key  a present key
  /// \return its values, in order
  virtual std::vector<long> Integers(const std::string& key) = 0;
  /// The sub-table `key` (error when it is not a table); context "<context> <key>".
  /// \param[in] key  a present key
  /// \return a source over the sub-table, owned by the caller
  virtual std::unique_ptr<SettingsSource> Table(const std::string& key) = 0;
  /// Marks `key` as known without reading it.
  /// \param[in] key  the key
  virtual void Accept(const std::string& key) = 0;
  /// Throws InputError listing the keys nothing read or accepted.
  virtual void Finish() const = 0;
  /// Throws InputError "<context>: key '<key>': <problem>".
  /// \param[in] key  the offending key
  /// \param[in] problem  what is wrong, e.g. "must be >= 0"
  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const;
};

/// A source with every key absent: the defaults.
class NoSettings : public SettingsSource {
 public:
  /// \param[in] context  prefix of its messages (see SettingsSource::context)
  explicit NoSettings(std::string context) : context_(std::move(context)) {}
  const std::string& context() const override { return context_; }
  bool Has(const std::string&) const override { return false; }
  double Number(const std::string& key) override { Absent(key); }
  long Integer(const std::string& key) override { Absent(key); }
  bool Bool(const std::string& key) override { Absent(key); }
  std::string String(const std::string& key) override { Absent(key); }
  std::vector<double> Numbers(const std::string& key) override { Absent(key); }
  std::vector<long> Integers(const std::string& key) override { Absent(key); }
  std::unique_ptr<SettingsSource> Table(const std::string& key) override { Absent(key); }
  void Accept(const std::string&) override {}
  void Finish() const override {}

 private:
  [[noreturn]] void Absent(const std::string& key) const;
  std::string context_;
};

/// A closed, open or half-open interval of numbers; infinite ends are unbounded.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();  ///< lower end (the setting's unit)
  double hi = std::numeric_limits<double>::infinity();   ///< upper end (the setting's unit)
  bool lo_open = false;                                  ///< lo itself excluded
  bool hi_open = false;                                  ///< hi itself excluded

  /// Whether `v` lies in the interval.
  /// \param[in] v  a value (the setting's unit)
  /// \return true when v is inside (NaN never is)
  bool Contains(double v) const;
  /// "[0, 1]", "(-1, 10)", ">= 0", "> 0", "<= 5", "any".
  /// \return the interval as text
  std::string Text() const;
};
/// [lo, infinity): `>= lo`.
/// \param[in] lo  the lower end (included)
/// \return the range
inline Range AtLeast(double lo) {
  return {lo, std::numeric_limits<double>::infinity(), false, false};
}
/// (lo, infinity): `> lo`.
/// \param[in] lo  the lower end (excluded)
/// \return the range
inline Range Above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false}; }
/// [lo, hi].
/// \param[in] lo  the lower end (included)
/// \param[in] hi  the upper end (included)
/// \return the range
inline Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
/// (lo, hi).
/// \param[in] lo  the lower end (excluded)
/// \param[in] hi  the upper end (excluded)
/// \return the range
inline Range Open(double lo, double hi) { return {lo, hi, true, true}; }
/// Every number.
/// \return the unbounded range
inline Range Any() { return {}; }

/// One row of a declaration, as listed and documented.
struct SettingInfo {
  std::string key;            ///< e.g. "null_damping"
  std::string type;           ///< number, integer, bool, enum, string, list of numbers, ..., table
  std::string default_value;  ///< the struct's default as TOML text, or a note (model-dependent)
  bool default_is_note = false;  ///< default_value is a note, not a TOML value
  std::string range;             ///< interval, choices, and the rules attached to the key
  std::string unit;              ///< e.g. "1/s" ("" when unitless)
  std::string doc;               ///< one line
};

/// The type-free face of a declaration: what the registry, `list` and the docs use.
class SettingsSchema {
 public:
  virtual ~SettingsSchema() = default;
  /// The table's name, e.g. "pseudoinverse" ([planners.pseudoinverse]).
  /// \return the name (valid for the schema's lifetime)
  virtual const std::string& name() const = 0;
  /// Every listed key, in declaration order, with the struct's defaults.
  /// \return one row per listed key
  virtual std::vector<SettingInfo> Info() const = 0;
  /// Reads every declared key of `source`, checks ranges and rules, rejects unknown keys; the
  /// settings struct, in a std::any. Throws InputError naming the key and its range.
  /// \param[in,out] source  the table (every key read or accepted, then Finish called)
  /// \return the settings struct S, in a std::any
  virtual std::any Parse(SettingsSource& source) const = 0;
  /// Parse of an empty table.
  /// \return the settings struct with its defaults, in a std::any
  std::any Defaults() const;
};

/// The names of an enum's values, as settings write them.
template <class E>
using EnumNames = std::vector<std::pair<E, std::string>>;

/// The name of `value` in `names` ("?" when absent).
template <class E>
/// \tparam E  the enum type
/// \param[in] names  the values' names
/// \param[in] value  a value
/// \return its name
std::string EnumName(const EnumNames<E>& names, E value) {
  for (const auto& [v, name] : names) {
    if (v == value) return name;
  }
  return "?";
}

/// Why `value` is outside `range` ("must be >= 0", "must be an integer in [2, 8]"), or "".
/// \param[in] range  the allowed interval
/// \param[in] value  the value (the setting's unit)
/// \param[in] integer  whether the setting is an integer (the message says so)
/// \return the problem, or "" when value is in range
std::string RangeProblem(const Range& range, double value, bool integer);

/// The settings table of one schema: markdown (docs/settings.md) or plain text (`list`).
/// \param[in] schema  the declaration whose Info() is listed
/// \param[in] markdown  a markdown table (true) or plain text (false)
/// \return the table, one row per key
std::string SettingsTable(const SettingsSchema& schema, bool markdown);
/// The settings table of these rows: markdown (docs/settings.md) or plain text (`list`).
/// \param[in] info  the rows
/// \param[in] markdown  a markdown table (true) or plain text (false)
/// \return the table, one row per entry of `info`
std::string SettingsTable(const std::vector<SettingInfo>& info, bool markdown);

/// A declaration for the settings struct S, built by chaining one call per key; modifiers
/// (Default, Rule, DependentRange) apply to the key declared last.
template <class S>
class SettingsDeclaration : public SettingsSchema {
 public:
  using Check = std::function<std::string(const S&)>;  ///< "" when fine, else the problem

  /// \param[in] name  the table's name, e.g. "pseudoinverse"
  explicit SettingsDeclaration(std::string name) : name_(std::move(name)) {}

  /// A number key: TOML integer or float, checked against `range`.
  /// \param[in] key  the TOML key
  /// \param[in] member  the struct's field
  /// \param[in] range  allowed values (in `unit`)
  /// \param[in] unit  e.g. "1/s", "" when unitless
  /// \param[in] doc  one line for `list --settings` and docs/settings.md
  /// \return *this, for chaining
  SettingsDeclaration& Number(const char* key, double S::*member, Range range, const char* unit,
                              const char* doc) {
    Add(
        key, "number", unit, doc,
        [key, member](S& s, SettingsSource& src) { s.*member = src.Number(key); },
        [member](const S& s) { return fmt::format("{:g}", s.*member); });
    last().value = [member](const S& s) { return s.*member; };
    SetRange(range, false);
    return *this;
  }

  /// An integer key, checked against `range` (parameters as in Number).
  /// \param[in] key  the TOML key
  /// \param[in] member  the struct's field
  /// \param[in] range  allowed values (in `unit`; integers)
  /// \param[in] unit  e.g. "ticks", "" when unitless
  /// \param[in] doc  one line for `list --settings` and docs/settings.md
  /// \return *this, for chaining
  SettingsDeclaration& Integer(const char* key, int S::*member, Range range, const char* unit,
                               const char* doc) {
    Add(
        key, "integer", unit, doc,
        [key, member](S& s, SettingsSource& src) {
          long v = src.Integer(key);
          if (v < INT_MIN || v > INT_MAX) src.Fail(key, "out of range");
          s.*member = static_cast<int>(v);
        },
        [member](const S& s) { return std::to_string(s.*member); });
    last().value = [member](const S& s) { return static_cast<double>(s.*member); };
    SetRange(range, true);
    return *this;
  }

  /// A boolean key (parameters as in Number).
  /// \param[in] key  the TOML key
  /// \param[in] member  the struct's field
  /// \param[in] doc  one line for `list --settings` and docs/settings.md
  /// \return *this, for chaining
  SettingsDeclaration& Bool(const char* key, bool S::*member, const char* doc) {
    Add(
        key, "bool", "", doc,
        [key, member](S& s, SettingsSource& src) { s.*member = src.Bool(key); },
        [member](const S& s) { return std::string(s.*member ? "true" : "false"); });
    return *this;
  }

  /// A typed enum (E may be bool) written as one of `names`.
  template <class E>
  /// \tparam E  the member's type
  /// \param[in] key  the TOML key (a string value)
  /// \param[in] member  the struct's field
  /// \param[in] names  each value and its name
  /// \param[in] doc  one line for `list --settings` and docs/settings.md
  /// \return *this, for chaining
  SettingsDeclaration& Enum(const char* key, E S::*member,
                            std::vector<std::pair<E, std::string>> names, const char* doc) {
    std::string choices = Quoted(names);
    Add(
        key, "enum", "", doc,
        [key, member, names, choices](S& s, SettingsSource& src) {
          std::string text = src.String(key);
          for (const auto& [value, name] : names) {
            if (name == text) {
              s.*member = value;
              return;
            }
          }
          src.Fail(key, "must be " + choices + ", not \"" + text + "\"");
        },
        [member, names](const S& s) {
          for (const auto& [value, name] : names) {
            if (value == s.*member) return "\"" + name + "\"";
          }
          return std::string("?");
        });
    last().info.range = choices;
    return *this;
  }

  /// A string among `choices` (kept as text, e.g. an NLopt algorithm name).
  /// \param[in] key  the TOML key (a string value)
  /// \param[in] member  the struct's field
  /// \param[in] choices  the allowed strings
  /// \param[in] doc  one line for `list --settings` and docs/settings.md
  /// \return *this, for chaining
  SettingsDeclaration& Choice(const char* key, std::string S::*member,
                              std::vector<std::string> choices, const char* doc) {
    std::string list;
    for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
    Add(
        key, "enum", "", doc,
        [key, member, choices, list](S& s, SettingsSource& src) {
          std::string text = src.String(key);
          for (const std::string& c : choices) {
            if (c == text) {
              s.*member = text;
              return;
            }
          }
          src.Fail(key, "unknown '" + text + "' (choices: " + list + ")");
        },
        [member](const S& s) { return "\"" + s.*member + "\""; });
    last().info.range = list;
    return *this;
  }

  /// Any string; give its rule with Rule.
  /// \param[in] key  the TOML key
  /// \param[in] member  the struct's field
  /// \param[in] doc  one line for `list --settings` and docs/settings.md
  /// \return *this, for chaining
  SettingsDeclaration& String(const char* key, std::string S::*member, const char* doc) {
    Add(
        key, "string", "", doc,
        [key, member](S& s, SettingsSource& src) { s.*member = src.String(key); },
        [member](const S& s) { return "\"" + s.*member + "\""; });
    return *this;
  }

  /// An array of numbers (parameters as in Number).
  /// \param[in] key  the TOML key
  /// \param[in] member  the struct's field
  /// \param[in] unit  the elements' unit, e.g. "m", "" when unitless
  /// \param[in] doc  one line for `list --settings` and docs/settings.md
  /// \return *this, for chaining
  SettingsDeclaration& Numbers(const char* key, std::vector<double> S::*member, const char* unit,
                               const char* doc) {
    Add(
        key, "list of numbers", unit, doc,
        [key, member](S& s, SettingsSource& src) { s.*member = src.Numbers(key); },
        [member](const S& s) { return fmt::format("[{}]", Join(s.*member)); });
    return *this;
  }

  /// An array of integers (parameters as in Number).
  /// \param[in] key  the TOML key
  /// \param[in] member  the struct's field
  /// \param[in] doc  one line for `list --settings` and docs/settings.md
  /// \return *this, for chaining
  SettingsDeclaration& Integers(const char* key, std::vector<int> S::*member, const char* doc) {
    Add(
        key, "list of integers", "", doc,
        [key, member](S& s, SettingsSource& src) {
          (s.*member).clear();
          for (long v : src.Integers(key)) {
            if (v < INT_MIN || v > INT_MAX) src.Fail(key, "out of range");
            (s.*member).push_back(static_cast<int>(v));
          }
        },
        [member](const S& s) { return fmt::format("[{}]", Join(s.*member)); });
    return *this;
  }

  /// A nested table parsed against the schema `schema_of` gives for the keys before it (null:
  /// no table allowed, `none` says why). The result lands in `member`, parsed from an empty
  /// table when the key is absent.
  /// \param[in] key  the TOML key of the sub-table
  /// \param[in] member  the struct's field, receiving the parsed settings
  /// \param[in] schema_of  the sub-table's schema given the keys before it (null: none allowed)
  /// \param[in] none  why no table is allowed, when schema_of gives null
  /// \param[in] range  the text listed in the range column
  /// \param[in] doc  one line for `list --settings` and docs/settings.md
  /// \return *this, for chaining
  SettingsDeclaration& Table(const char* key, std::any S::*member,
                             std::function<const SettingsSchema*(const S&)> schema_of,
                             const char* none, const char* range, const char* doc) {
    Add(
        key, "table", "", doc,
        [key, member, schema_of, none](S& s, SettingsSource& src) {
          const SettingsSchema* schema = schema_of(s);
          if (!schema) {
            if (src.Has(key)) src.Fail(key, none);
            s.*member = std::any();
            return;
          }
          if (src.Has(key)) {
            s.*member = schema->Parse(*src.Table(key));
          } else {
            NoSettings empty(src.context() + " " + key);
            s.*member = schema->Parse(empty);
          }
        },
        [](const S&) { return std::string("{}"); });
    last().always_read = true;
    last().info.range = range;
    return *this;
  }

  /// The keys of `inner`, stored in s.*member (settings shared by several strategies).
  template <class T>
  /// \tparam T  the included settings struct
  /// \param[in] member  the struct's field of type T
  /// \param[in] inner  T's declaration (its entries are copied)
  /// \return *this, for chaining
  SettingsDeclaration& Include(T S::*member, const SettingsDeclaration<T>& inner) {
    for (const auto& e : inner.entries_) {
      Entry wrapped;
      wrapped.info = e.info;
      wrapped.always_read = e.always_read;
      wrapped.listed = e.listed;
      auto read = e.read;
      auto show = e.show;
      if (read) {
        wrapped.read = [member, read](S& s, SettingsSource& src) { read(s.*member, src); };
      }
      wrapped.show = [member, show](const S& s) { return show(s.*member); };
      for (const auto& check : e.checks) {
        wrapped.checks.push_back([member, check](const S& s) { return check(s.*member); });
      }
      entries_.push_back(std::move(wrapped));
    }
    return *this;
  }

  /// A nested table `key` of keys declared by `inner`, parsed over the current value of s.*member
  /// (so a preset's values hold for the keys it does not set). Listed as "key.inner_key".
  template <class T>
  /// \tparam T  the grouped settings struct
  /// \param[in] key  the TOML key of the nested table
  /// \param[in] member  the struct's field of type T
  /// \param[in] inner  T's declaration (a static: it is referenced)
  /// \return *this, for chaining
  SettingsDeclaration& Group(const char* key, T S::*member, const SettingsDeclaration<T>& inner) {
    const SettingsDeclaration<T>* in = &inner;  ///< declarations are static
    Add(
        key, "table", "", "",
        [key, member, in](S& s, SettingsSource& src) {
          s.*member = in->ParseOnto(*src.Table(key), s.*member);
        },
        [](const S&) { return std::string("{}"); });
    last().listed = false;
    for (const auto& e : inner.entries_) {
      Entry listed;
      listed.info = e.info;
      listed.info.key = std::string(key) + "." + e.info.key;
      auto show = e.show;
      listed.show = [member, show](const S& s) { return show(s.*member); };
      entries_.push_back(std::move(listed));  ///< no read: Group's own entry parses the table
    }
    return *this;
  }

  /// The default shown in the docs when it is not the struct's (e.g. chosen from the model).
  /// \param[in] text  the note shown as the default
  /// \return *this, for chaining
  SettingsDeclaration& Default(const char* text) {
    last().default_note = text;
    return *this;
  }

  /// A rule checked after the key is read; `doc` is appended to its range. After a Group, the rule
  /// is the group table's (checked once the table is read), listed with its last key.
  /// \param[in] check  the rule ("" when fine, else the problem)
  /// \param[in] doc  its description, appended to the range column
  /// \return *this, for chaining
  SettingsDeclaration& Rule(Check check, const char* doc) {
    Entry* target = &last();
    for (auto it = entries_.rbegin(); !target->read && it != entries_.rend(); ++it) {
      if (it->read) target = &*it;
    }
    target->checks.push_back(std::move(check));
    Append(doc);
    return *this;
  }

  /// Replaces the key's range by one that depends on the keys before it, described by `doc`.
  /// \param[in] range  the range given the keys before it
  /// \param[in] doc  its description, replacing the range column
  /// \return *this, for chaining
  SettingsDeclaration& DependentRange(std::function<Range(const S&)> range, const char* doc) {
    Entry& e = last();
    e.checks.erase(e.checks.begin());  ///< the static range is always the first check
    const bool integer = e.info.type == "integer";
    e.checks.insert(e.checks.begin(), RangeCheck(std::move(range), e.value, integer));
    e.info.range = doc;
    return *this;
  }

  /// The table's name.
  /// \return the name given to the constructor
  const std::string& name() const override { return name_; }

  /// Every listed key, with the defaults of S{}.
  /// \return InfoAt(S{})
  std::vector<SettingInfo> Info() const override { return InfoAt(S{}); }

  /// Info with the defaults shown from `values` (e.g. a preset's).
  /// \param[in] values  the settings whose values are shown as defaults
  /// \return one row per listed key, in declaration order
  std::vector<SettingInfo> InfoAt(const S& values) const {
    std::vector<SettingInfo> out;
    for (const Entry& e : entries_) {
      if (!e.listed) continue;
      SettingInfo info = e.info;
      info.default_value = e.default_note.empty() ? e.show(values) : e.default_note;
      info.default_is_note = !e.default_note.empty();
      out.push_back(info);
    }
    return out;
  }

  /// \param[in,out] source  the table (every key read or accepted, then Finish called)
  /// \return ParseTyped(source), in a std::any
  std::any Parse(SettingsSource& source) const override { return ParseTyped(source); }

  /// Parse, typed: the settings struct itself.
  /// \param[in,out] source  the table (every key read or accepted, then Finish called)
  /// \return the settings struct
  S ParseTyped(SettingsSource& source) const { return ParseOnto(source, S{}); }

  /// Parse over `initial` instead of the struct's defaults: absent keys keep its values (a
  /// preset's, or an enclosing table's).
  /// \param[in,out] source  the table (every key read or accepted, then Finish called)
  /// \param[in] initial  the values of absent keys
  /// \return the settings struct
  S ParseOnto(SettingsSource& source, S initial) const {
    S s = std::move(initial);
    for (const Entry& e : entries_) {
      if (!e.read) continue;  ///< a group's keys, listed for the docs only
      if (e.always_read || source.Has(e.info.key)) e.read(s, source);
      for (const Check& check : e.checks) {
        std::string problem = check(s);
        if (!problem.empty()) source.Fail(e.info.key, problem);
      }
    }
    source.Finish();
    return s;
  }

 private:
  template <class U>
  friend class SettingsDeclaration;

  struct Entry {
    SettingInfo info;
    std::string default_note;
    bool always_read = false;
    bool listed = true;  ///< in Info (a group's own entry is not; its keys are)
    std::function<void(S&, SettingsSource&)> read;
    std::function<std::string(const S&)> show;
    std::function<double(const S&)> value;  ///< numbers and integers: the member's value
    std::vector<Check> checks;
  };

  template <class V>
  static std::string Join(const std::vector<V>& values) {
    std::string out;
    for (const V& v : values)
      out += (out.empty() ? "" : ", ") + fmt::format("{:g}", static_cast<double>(v));
    return out;
  }

  template <class E>
  static std::string Quoted(const std::vector<std::pair<E, std::string>>& names) {
    std::string out;
    for (size_t i = 0; i < names.size(); ++i) {
      out += (i == 0                  ? ""
              : i + 1 == names.size() ? " or "
                                      : ", ") +
             ("\"" + names[i].second + "\"");
    }
    return out;
  }

  static Check RangeCheck(std::function<Range(const S&)> range_of,
                          std::function<double(const S&)> value, bool integer) {
    return [range_of, value, integer](const S& s) -> std::string {
      return RangeProblem(range_of(s), value(s), integer);
    };
  }

  void Add(const char* key, const char* type, const char* unit, const char* doc,
           std::function<void(S&, SettingsSource&)> read,
           std::function<std::string(const S&)> show) {
    Entry e;
    e.info.key = key;
    e.info.type = type;
    e.info.unit = unit;
    e.info.doc = doc;
    e.read = std::move(read);
    e.show = std::move(show);
    entries_.push_back(std::move(e));
  }

  void SetRange(Range range, bool integer) {
    last().info.range = range.Text();
    last().checks.push_back(RangeCheck([range](const S&) { return range; }, last().value, integer));
  }

  void Append(const char* doc) {
    std::string& range = last().info.range;
    range += (range.empty() ? "" : "; ") + std::string(doc);
  }

  Entry& last() { return entries_.back(); }

  std::string name_;
  std::vector<Entry> entries_;
};

}  // namespace basereact

#endif  // BASEREACT_SETTINGS_SETTINGS_H_
