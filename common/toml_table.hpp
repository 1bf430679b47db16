// common/toml_table.hpp - a parameter struct's TOML face: one row per field (section,
// key, kind, where it lives in the struct, legal range, what it means). Parsing over the
// defaults, range checks and writing all walk the one table, so a field added to the table
// is read, checked and written alike. sim/config (the world) and ground/train/train_config
// ([train]) are two such tables over the same file.
//
// Errors are InputError naming the source, line, field and value:
//   SOURCE:LINE: field 'section.key' = VALUE is out of range [LO, HI] (DOC)
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace pinpoint {

inline constexpr double kTomlInf = 1e300;  // an open upper bound (written "inf")

enum class TomlKind { kReal, kInteger, kBoolean, kText, kVector3 };

// One field, type-erased: get(object) points at a double, int, bool, std::string or
// double[3] in the object. Text fields with a setter (an enum, a checked choice) read
// through set(object, value, at), which throws InputError starting with `at`, and write
// show(object).
struct TomlField {
  std::string section;
  std::string key;
  TomlKind kind;
  std::function<void*(void*)> get;
  double lo = 0.0;
  double hi = 0.0;
  std::string doc;
  std::function<void(void*, const std::string& value, const std::string& at)> set;
  std::function<std::string(void*)> show;
};

// Which top-level sections a table passes over (another table reads them).
using TomlSkip = std::function<bool(const std::string& section)>;

void toml_parse(const std::vector<TomlField>& fields, const std::string& text, const std::string& source, void* object,
                const TomlSkip& skip);
void toml_check_ranges(const std::vector<TomlField>& fields, void* object, const std::string& source);
// How text values are written: toml++'s own form (a literal string 'like this' where it
// can), or always a basic string "like this" with \" and \\ escaped. Each table keeps
// the form its files have always had.
enum class TomlQuotes { kToml, kBasic };
// "[section]" lines between sections, "key = value", and "  # doc" when `docs`.
std::string toml_write(const std::vector<TomlField>& fields, void* object, bool docs, TomlQuotes quotes);
// A double as a TOML float ("2430.0", not the integer "2430").
std::string toml_real(double v);

template <class C>
class TomlTable {
 public:
  void real(std::string section, std::string key, std::function<double&(C&)> f, double lo, double hi, std::string doc) {
    add(
        std::move(section), std::move(key), TomlKind::kReal, [f](void* o) -> void* { return &f(obj(o)); }, lo, hi,
        std::move(doc));
  }
  void integer(std::string section, std::string key, std::function<int&(C&)> f, double lo, double hi, std::string doc) {
    add(
        std::move(section), std::move(key), TomlKind::kInteger, [f](void* o) -> void* { return &f(obj(o)); }, lo, hi,
        std::move(doc));
  }
  void boolean(std::string section, std::string key, std::function<bool&(C&)> f, std::string doc) {
    add(
        std::move(section), std::move(key), TomlKind::kBoolean, [f](void* o) -> void* { return &f(obj(o)); }, 0, 1,
        std::move(doc));
  }
  void text(std::string section, std::string key, std::function<std::string&(C&)> f, std::string doc) {
    add(
        std::move(section), std::move(key), TomlKind::kText, [f](void* o) -> void* { return &f(obj(o)); }, 0, 0,
        std::move(doc));
  }
  // Three doubles (x, y, z), each in [lo, hi].
  void vector3(std::string section, std::string key, std::function<double*(C&)> f, double lo, double hi,
               std::string doc) {
    add(
        std::move(section), std::move(key), TomlKind::kVector3, [f](void* o) -> void* { return f(obj(o)); }, lo, hi,
        std::move(doc));
  }
  // A text field read by `set` (InputError starting with `at` for a bad value) and written as show(c).
  void choice(std::string section, std::string key, std::function<void(C&, const std::string&, const std::string&)> set,
              std::function<std::string(const C&)> show, std::string doc) {
    TomlField f{std::move(section), std::move(key), TomlKind::kText, nullptr, 0, 0, std::move(doc), nullptr, nullptr};
    f.set = [set](void* o, const std::string& v, const std::string& at) { set(obj(o), v, at); };
    f.show = [show](void* o) { return show(obj(o)); };
    fields_.push_back(std::move(f));
  }

  // Reads `text` (`source` names it in errors) over the values already in `c`.
  void parse(const std::string& text, const std::string& source, C& c, const TomlSkip& skip = {}) const {
    toml_parse(fields_, text, source, &c, skip);
  }
  void check_ranges(const C& c, const std::string& source) const {
    C copy = c;
    toml_check_ranges(fields_, &copy, source);
  }
  std::string write(const C& c, bool docs, TomlQuotes quotes) const {
    C copy = c;
    return toml_write(fields_, &copy, docs, quotes);
  }
  const std::vector<TomlField>& fields() const { return fields_; }

 private:
  static C& obj(void* o) { return *static_cast<C*>(o); }
  void add(std::string section, std::string key, TomlKind kind, std::function<void*(void*)> get, double lo, double hi,
           std::string doc) {
    fields_.push_back(
        {std::move(section), std::move(key), kind, std::move(get), lo, hi, std::move(doc), nullptr, nullptr});
  }
  std::vector<TomlField> fields_;
};

}  // namespace pinpoint
