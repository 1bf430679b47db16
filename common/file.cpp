#include "common/file.hpp"

#include <fstream>
#include <sstream>

#include "common/error.hpp"

namespace pinpoint {

std::optional<std::string> read_file_if_present(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string read_file(const std::string& path, const std::string& what) {
  std::optional<std::string> bytes = read_file_if_present(path);
  if (!bytes) throw InputError(path + ": cannot open " + what);
  return std::move(*bytes);
}

}  // namespace pinpoint
