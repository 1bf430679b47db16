#include "common/file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "common/error.hpp"

namespace pinpoint {
namespace {
// Reads the whole stream; false on a read error (EIO, EISDIR, ...), which an ifstream's
// rdbuf() copy would have turned into a short or empty file.
bool read_all(std::FILE* f, std::string& out, int& error) {
  char buf[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, f);
    out.append(buf, n);
    if (n < sizeof buf) break;
  }
  error = std::ferror(f) ? errno : 0;
  return error == 0;
}
}  // namespace

std::optional<std::string> read_file_if_present(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return std::nullopt;
  std::string bytes;
  int error = 0;
  const bool ok = read_all(f, bytes, error);
  std::fclose(f);
  if (!ok) throw InputError(path + ": read error: " + std::strerror(error));
  return bytes;
}

std::string read_file(const std::string& path, const std::string& what) {
  std::optional<std::string> bytes = read_file_if_present(path);
  if (!bytes) throw InputError(path + ": cannot open " + what);
  return std::move(*bytes);
}

}  // namespace pinpoint
