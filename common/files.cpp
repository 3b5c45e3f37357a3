#include "common/files.hpp"

#include <fstream>
#include <sstream>

#include "common/error.hpp"

namespace gbmlab {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_input_error(path.string(), 0, "", "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace gbmlab
