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

}  // namespace pinpoint
