#include "output_file.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "command_line.hpp"

namespace wiper::tools {

void write_atomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".partial";
  {
    std::ofstream file(temporary);
    file << text << '\n';
    if (!file) {
      std::remove(temporary.c_str());
      throw InputError("cannot write '" + path + "'");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::remove(temporary.c_str());
    throw InputError("cannot write '" + path + "': " + error.message());
  }
}

}  // namespace wiper::tools
