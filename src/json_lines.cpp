#include "abt/support/json_lines.hpp"

#include <cerrno>
#include <cstring>
#include <ios>
#include <string>

namespace abt::support {

std::ofstream open_for_append(const std::filesystem::path& path) {
  // errno is read at once: the stream sets no reason of its own, and the
  // next library call may overwrite it.
  errno = 0;
  std::ofstream out(path, std::ios::out | std::ios::app);
  if (!out) {
    const int error = errno;
    throw OutputError("'" + path.string() + "' cannot be opened for appending" +
                      (error != 0 ? std::string(": ") + std::strerror(error) : std::string()));
  }
  return out;
}

void JsonLines::write_text(std::string_view text) {
  // Written piece by piece between the line breaks rather than copied.
  while (!text.empty()) {
    const std::size_t cut = text.find_first_of("\r\n");
    out_ << text.substr(0, cut);
    if (cut == std::string_view::npos) break;
    text.remove_prefix(cut + 1);
  }
  out_ << '\n';
  out_.flush();
  if (!out_) throw OutputError("writing a JSON line failed");
  ++lines_;
}

}  // namespace abt::support
