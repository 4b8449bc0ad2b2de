#pragma once
// Case files (TOML) with typed access and unknown-key detection.
// Every key a reader asks for is recorded; check_all_used() then reports any key in the file
// that no reader asked for (a typo), naming the file, the key and the keys that table accepts.
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "common/error.hpp"

namespace flapsim {

class Section;

class Case {
 public:
  static Case load(const std::filesystem::path& file);                 // InputError on syntax
  static Case from_string(std::string_view text, std::string label = "<string>");
  const std::string& file() const { return st_->file; }
  Section root() const;
  // Case name: [case] name, else the file stem.
  std::string name() const;
  // Throws InputError for the first key that no reader asked for.
  void check_all_used() const;
  // The keys (and tables) at the top of the document, in file order.
  std::vector<std::string> top_keys() const;
  // The parsed document as TOML text (echoed into outputs).
  std::string dump() const;
  // A fresh copy of this case (nothing marked used) with values replaced or added: `set` maps
  // key paths, spelled as check_all_used names them ("grid.points", "block[1].spacing"), to
  // values; missing tables on the way are created. `where` names the table `set` came from in
  // messages (an index past the end of an array, or a path through a non-table).
  Case with(const toml::table& set, const std::string& where) const;

  struct State {
    std::string file;
    toml::table doc;
    std::set<std::string> used;     // full key paths read or probed
  };

 private:
  std::shared_ptr<State> st_;
};

// The name of `known` closest to `name` (edit distance at most 2, ignoring case), "" if none:
// the "did you mean" of a misspelled key or table.
std::string nearest_name(const std::string& name, const std::vector<std::string>& known);

// A table inside a case (the root, a [table], or one element of an [[array]]).
class Section {
 public:
  Section(std::shared_ptr<Case::State> st, const toml::table* t, std::string prefix)
      : st_(std::move(st)), t_(t), prefix_(std::move(prefix)) {}

  bool has(std::string_view key) const;
  bool is_table(std::string_view key) const;   // present and a table (does not mark it used)
  Section sub(std::string_view key) const;             // a missing table reads as empty
  // A table taken whole, every key below it marked used (its keys are data, not settings:
  // override paths of a study level); a missing table reads as empty.
  const toml::table& raw_table(std::string_view key) const;
  std::vector<Section> array(std::string_view key) const;   // [[key]] elements

  double get(std::string_view key, double def) const;
  long get(std::string_view key, long def) const;
  int get(std::string_view key, int def) const;   // InputError outside int's range (no truncation)
  bool get(std::string_view key, bool def) const;
  std::string get(std::string_view key, const char* def) const;
  std::string get(std::string_view key, const std::string& def) const { return get(key, def.c_str()); }
  std::vector<double> get(std::string_view key, const std::vector<double>& def) const;
  std::vector<long> get(std::string_view key, const std::vector<long>& def) const;
  std::vector<std::string> get(std::string_view key, const std::vector<std::string>& def) const;
  std::array<double, 3> get(std::string_view key, const std::array<double, 3>& def) const;

  double require_double(std::string_view key) const;
  std::string require_string(std::string_view key) const;

  // Checked reads: value > 0 (or >= lo) else InputError naming the key.
  double positive(std::string_view key, double def) const;
  long positive(std::string_view key, long def) const;
  int positive(std::string_view key, int def) const;
  // An integer in [lo, hi] else InputError naming the key, the range and the value as written.
  long in_range(std::string_view key, long def, long lo, long hi, const std::string& why = "") const;
  // A string from a fixed set.
  std::string choice(std::string_view key, const char* def, std::initializer_list<const char*> allowed) const;

  std::string path(std::string_view key) const;       // "prefix.key"
  const std::string& file() const { return st_->file; }
  [[noreturn]] void fail(std::string_view key, const std::string& expected, const std::string& got = "") const;

 private:
  const toml::node* node(std::string_view key) const;  // marks the key used
  std::shared_ptr<Case::State> st_;
  const toml::table* t_;
  std::string prefix_;
};

}  // namespace flapsim
