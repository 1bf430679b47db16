// Reading a whole file into memory (configurations, checkpoints, weight blobs).
#pragma once
#include <optional>
#include <string>

namespace pinpoint {
// The bytes of `path`; InputError "PATH: cannot open WHAT" when it cannot be opened.
std::string read_file(const std::string& path, const std::string& what);
// The bytes of `path`, or nothing when it cannot be opened; InputError on a read error
// (an unreadable file never reads as an empty one).
std::optional<std::string> read_file_if_present(const std::string& path);
}  // namespace pinpoint
