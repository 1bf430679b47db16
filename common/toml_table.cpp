#include "common/toml_table.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <toml++/toml.h>

#include "common/error.hpp"
#include "common/format.hpp"

namespace pinpoint {
namespace {

std::string where(const std::string& source, const toml::source_region& region) {
  return region.begin.line > 0 ? source + ":" + std::to_string(region.begin.line) : source;
}

std::string name_of(const TomlField& f) { return f.section + "." + f.key; }

// Range ends and values as the field's kind is written (integers without ".0").
std::string show_number(double v, const TomlField& f) {
  if (v >= kTomlInf) return "inf";
  return f.kind == TomlKind::kInteger ? format_double(v) : toml_real(v);
}

void check_range(double v, const TomlField& f, const std::string& at) {
  if (!std::isfinite(v) || v < f.lo || v > f.hi) {
    throw InputError(at + ": field '" + name_of(f) + "' = " + show_number(v, f) + " is out of range [" +
                     show_number(f.lo, f) + ", " + show_number(f.hi, f) + "] (" + f.doc + ")");
  }
}

double read_number(const toml::node& node, const std::string& at, const std::string& name) {
  if (auto v = node.value<double>()) {
    if (node.is_number()) return *v;
  }
  std::ostringstream os;
  os << at << ": field '" << name << "' must be a number, got " << node.type();
  throw InputError(os.str());
}

void read_field(const TomlField& f, const toml::node& node, const std::string& at, void* object) {
  const std::string name = name_of(f);
  switch (f.kind) {
    case TomlKind::kReal: {
      const double v = read_number(node, at, name);
      check_range(v, f, at);
      *static_cast<double*>(f.get(object)) = v;
      return;
    }
    case TomlKind::kInteger: {
      auto v = node.value<std::int64_t>();
      if (!node.is_integer() || !v) throw InputError(at + ": field '" + name + "' must be an integer");
      check_range(static_cast<double>(*v), f, at);
      *static_cast<int*>(f.get(object)) = static_cast<int>(*v);
      return;
    }
    case TomlKind::kBoolean:
      if (!node.is_boolean()) throw InputError(at + ": field '" + name + "' must be true or false");
      *static_cast<bool*>(f.get(object)) = *node.value<bool>();
      return;
    case TomlKind::kText: {
      if (!node.is_string()) throw InputError(at + ": field '" + name + "' must be a string");
      const std::string v = *node.value<std::string>();
      if (f.set) {
        f.set(object, v, at);
      } else {
        *static_cast<std::string*>(f.get(object)) = v;
      }
      return;
    }
    case TomlKind::kVector3: {
      const toml::array* arr = node.as_array();
      if (!arr || arr->size() != 3)
        throw InputError(at + ": field '" + name + "' must be an array of 3 numbers [x, y, z]");
      double v[3];
      for (std::size_t i = 0; i < 3; ++i) {
        v[i] = read_number(*arr->get(i), at, name + "[" + std::to_string(i) + "]");
        check_range(v[i], f, at);
      }
      double* dst = static_cast<double*>(f.get(object));
      for (int i = 0; i < 3; ++i) dst[i] = v[i];
      return;
    }
  }
}

}  // namespace

std::string toml_real(double v) {
  std::string s = format_double(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // TOML float, not integer
  return s;
}

void toml_parse(const std::vector<TomlField>& fields, const std::string& text, const std::string& source, void* object,
                const TomlSkip& skip) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": TOML syntax error: " << e.description();
    throw InputError(os.str());
  }
  for (auto&& [sec_key, sec_node] : root) {
    const std::string sec(sec_key.str());
    if (skip && skip(sec)) continue;  // another table reads it from the same file
    bool known = false;
    for (const TomlField& f : fields) known = known || f.section == sec;
    if (!known) throw InputError(where(source, sec_node.source()) + ": unknown configuration section '" + sec + "'");
    const toml::table* table = sec_node.as_table();
    if (!table) throw InputError(where(source, sec_node.source()) + ": '" + sec + "' must be a table");
    for (auto&& [key, node] : *table) {
      const std::string k(key.str());
      const TomlField* field = nullptr;
      for (const TomlField& f : fields) {
        if (f.section == sec && f.key == k) field = &f;
      }
      const std::string at = where(source, node.source());
      if (!field) throw InputError(at + ": unknown configuration key '" + sec + "." + k + "'");
      read_field(*field, node, at, object);
    }
  }
}

void toml_check_ranges(const std::vector<TomlField>& fields, void* object, const std::string& source) {
  for (const TomlField& f : fields) {
    switch (f.kind) {
      case TomlKind::kReal:
        check_range(*static_cast<double*>(f.get(object)), f, source);
        break;
      case TomlKind::kInteger:
        check_range(*static_cast<int*>(f.get(object)), f, source);
        break;
      case TomlKind::kVector3:
        for (int i = 0; i < 3; ++i) check_range(static_cast<double*>(f.get(object))[i], f, source);
        break;
      case TomlKind::kBoolean:
      case TomlKind::kText:
        break;
    }
  }
}

std::string toml_write(const std::vector<TomlField>& fields, void* object, bool docs, TomlQuotes quotes) {
  std::ostringstream os;
  std::string current;
  for (const TomlField& f : fields) {
    if (f.section != current) {
      os << (current.empty() ? "" : "\n") << "[" << f.section << "]\n";
      current = f.section;
    }
    os << f.key << " = ";
    switch (f.kind) {
      case TomlKind::kReal:
        os << toml_real(*static_cast<double*>(f.get(object)));
        break;
      case TomlKind::kInteger:
        os << *static_cast<int*>(f.get(object));
        break;
      case TomlKind::kBoolean:
        os << (*static_cast<bool*>(f.get(object)) ? "true" : "false");
        break;
      case TomlKind::kText: {
        const std::string v = f.show ? f.show(object) : *static_cast<std::string*>(f.get(object));
        if (quotes == TomlQuotes::kToml) {
          os << toml::value<std::string>(v);
        } else {
          // A basic string: quotes, backslashes and control characters escaped (a file
          // name may hold a newline; the stored configuration must still parse).
          os << '"';
          for (char ch : v) {
            const auto u = static_cast<unsigned char>(ch);
            if (ch == '"' || ch == '\\') {
              os << '\\' << ch;
            } else if (ch == '\n') {
              os << "\\n";
            } else if (ch == '\t') {
              os << "\\t";
            } else if (ch == '\r') {
              os << "\\r";
            } else if (u < 0x20 || u == 0x7f) {
              char buf[8];
              std::snprintf(buf, sizeof buf, "\\u%04x", u);
              os << buf;
            } else {
              os << ch;
            }
          }
          os << '"';
        }
        break;
      }
      case TomlKind::kVector3: {
        const double* v = static_cast<const double*>(f.get(object));
        os << "[" << toml_real(v[0]) << ", " << toml_real(v[1]) << ", " << toml_real(v[2]) << "]";
        break;
      }
    }
    if (docs) os << "  # " << f.doc;
    os << "\n";
  }
  return os.str();
}

}  // namespace pinpoint
