#include "yaml_field.hpp"

#include <fstream>
#include <sstream>

namespace abt::detail {

YAML::Node load_yaml(std::string_view yaml, const std::string& source) {
  try {
    return YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    std::string at = source;
    if (e.mark.line >= 0) {
      at += ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1);
    }
    raise<InvalidArgument>(at + ": not valid YAML: " + e.msg);
  }
}

std::string read_text_file(const std::filesystem::path& path, std::string_view what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) raise<InvalidArgument>(path.string() + ": cannot open the " + std::string(what));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) raise<InvalidArgument>(path.string() + ": cannot read the " + std::string(what));
  return text.str();
}

}  // namespace abt::detail
