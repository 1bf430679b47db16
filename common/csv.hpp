// The small CSV dialect of our files: comma-separated, no quoting, one header line,
// cells trimmed of blanks (and of a trailing CR). Errors name file:line and the column.
#pragma once
#include <string>
#include <vector>

namespace pinpoint {

std::vector<std::string> split_csv_line(const std::string& line);
// The cell as a double (strtod syntax, so "nan" and "inf" too); InputError
// "<where>: column '<column>' value '<cell>' is not a number" otherwise.
double parse_csv_number(const std::string& cell, const std::string& where, const std::string& column);

// `s` fit for an error message: at most `max_chars` characters, control and non-ASCII
// bytes as \xNN, and "... (N bytes)" when cut (a binary file's first "line" can be huge).
std::string excerpt(const std::string& s, std::size_t max_chars = 80);
// Throws InputError naming `path` when it is a folder or not a regular file (an
// ifstream opens a folder and reads it as empty), or cannot be opened for reading.
void check_readable_file(const std::string& path, const std::string& what);
// Why a header line is not the expected one, in words: a UTF-8 byte-order mark, a
// binary file, or the line itself (excerpted) against the expected header.
std::string header_problem(const std::string& line, const std::string& expected);

}  // namespace pinpoint
