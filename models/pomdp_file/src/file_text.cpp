// Reading a problem file's bytes (plain or gzipped), the error and warning
// types, and the choice between the two formats.
#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>

#include "abt/pomdp_file/read.hpp"

namespace abt::pomdp_file {

namespace {

std::string located(const std::string& file, std::size_t line, std::size_t column,
                    const std::string& message) {
  if (line == 0) return file + ": " + message;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + message;
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& message) {
  throw ParseError(path.string(), 0, 0, message);
}

/// The first bytes of a file, to tell gzip from text.
bool starts_with_gzip_magic(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char magic[2] = {0, 0};
  in.read(reinterpret_cast<char*>(magic), 2);
  return in.gcount() == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
}

std::string read_plain(const std::filesystem::path& path, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open the file: ") + std::strerror(errno));
  std::string text;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    const auto n = static_cast<std::size_t>(in.gcount());
    if (text.size() + n > max_bytes) {
      fail(path, "the file is larger than the limit of " + std::to_string(max_bytes) +
                     " bytes (ReadLimits::max_bytes)");
    }
    text.append(buffer, n);
  }
  if (in.bad()) fail(path, "reading the file failed");
  return text;
}

std::string read_gzip(const std::filesystem::path& path, std::size_t max_bytes) {
  const std::unique_ptr<gzFile_s, int (*)(gzFile)> file(gzopen(path.c_str(), "rb"), gzclose);
  if (!file) fail(path, std::string("cannot open the file: ") + std::strerror(errno));
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const int n = gzread(file.get(), buffer, sizeof buffer);
    if (n < 0) {
      int code = 0;
      const char* message = gzerror(file.get(), &code);
      fail(path, std::string("the gzip stream is damaged: ") + (message ? message : "unknown"));
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > max_bytes) {
      fail(path, "the file unpacks to more than the limit of " + std::to_string(max_bytes) +
                     " bytes (ReadLimits::max_bytes)");
    }
    text.append(buffer, static_cast<std::size_t>(n));
  }
  // A truncated stream ends the reads early; gzerror tells.
  int code = Z_OK;
  const char* message = gzerror(file.get(), &code);
  if (code != Z_OK && code != Z_STREAM_END) {
    fail(path, std::string("the gzip stream is damaged: ") + (message ? message : "unknown"));
  }
  return text;
}

}  // namespace

ParseError::ParseError(std::string file, std::size_t line, std::size_t column, std::string message)
    : InvalidArgument(located(file, line, column, message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      message_(std::move(message)) {}

std::string Warning::to_string() const { return located(file, line, column, message); }

std::string read_file_text(const std::filesystem::path& path, std::size_t max_bytes) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) fail(path, "is a folder, not a file");
  if (!std::filesystem::exists(path, error)) fail(path, "no such file");
  return starts_with_gzip_magic(path) ? read_gzip(path, max_bytes) : read_plain(path, max_bytes);
}

LoadedModel read_model_file(const std::filesystem::path& path, const ReadOptions& options) {
  const std::string text = read_file_text(path, options.limits.max_bytes);
  const std::size_t start = text.starts_with("\xEF\xBB\xBF") ? 3 : 0;  // a UTF-8 mark
  const std::size_t first = text.find_first_not_of(" \t\r\n", start);
  const bool xml = first != std::string::npos && text[first] == '<';
  return xml ? parse_pomdpx(text, path.string(), options)
             : parse_pomdp(text, path.string(), options);
}

}  // namespace abt::pomdp_file
