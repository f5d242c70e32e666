#include "host/core/error.hpp"

namespace cf {

std::string where(const std::string& file, long line) {
  if (line > 0) return file + ":" + std::to_string(line) + ": ";
  return file + ": ";
}

void throw_data_error(const std::string& kind, const std::string& file, long line, const std::string& msg) {
  throw DataError(kind, where(file, line) + msg);
}

}  // namespace cf
