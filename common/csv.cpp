#include "common/csv.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "common/error.hpp"

namespace pinpoint {

namespace {
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}
}  // namespace

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += ch;
    }
  }
  out.push_back(trim(cur));
  return out;
}

double parse_csv_number(const std::string& cell, const std::string& where, const std::string& column) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size() || errno == ERANGE) {
    throw InputError(where + ": column '" + column + "' value '" + excerpt(cell) + "' is not a number");
  }
  return v;
}

std::string excerpt(const std::string& s, std::size_t max_chars) {
  std::string out;
  std::size_t i = 0;
  for (; i < s.size() && out.size() < max_chars; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      out += b;
    }
  }
  if (i < s.size()) out += "... (" + std::to_string(s.size()) + " bytes)";
  return out;
}

void check_readable_file(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(path + ": cannot open " + what + " (no such file)");
  if (fs::is_directory(st)) throw InputError(path + ": is a folder, not " + what);
  if (!fs::is_regular_file(st)) throw InputError(path + ": not a regular file (" + what + " expected)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open " + what + " (permission denied?)");
}

std::string header_problem(const std::string& line, const std::string& expected) {
  if (line.compare(0, 3, "\xEF\xBB\xBF") == 0) {
    return "header starts with a UTF-8 byte-order mark (bytes EF BB BF, invisible in most editors); save the file "
           "as UTF-8 without BOM (expected '" +
           expected + "')";
  }
  std::size_t binary = 0;
  for (const char ch : line) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f) ++binary;
  }
  if (binary > 0) {
    return "not a text CSV: the first line (" + std::to_string(line.size()) + " bytes) holds " +
           std::to_string(binary) + " control bytes, starting '" + excerpt(line, 40) + "' (expected the header '" +
           expected + "')";
  }
  return "header is '" + excerpt(line, 200) + "', expected '" + expected + "'";
}

}  // namespace pinpoint
