#include "abt/support/progress.hpp"

#include <algorithm>

#include "abt/support/format.hpp"

#if defined(_WIN32)
#include <io.h>
#else
#include <unistd.h>
#endif

namespace abt::support {

std::string progress_line(std::size_t done, std::size_t total, double elapsed_seconds,
                          std::size_t width) {
  done = std::min(done, total);
  const std::size_t filled = total > 0 ? width * done / total : width;
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on a chain of +.
  std::string line = "[";
  line.append(filled, '#');
  line.append(width - filled, '.');
  line += "]  ";
  line += std::to_string(done);
  line += '/';
  line += std::to_string(total);
  line += " runs  ";
  line += format_fixed(elapsed_seconds, 1);
  line += " s elapsed";
  if (done > 0 && done < total) {
    const double left = elapsed_seconds / static_cast<double>(done) * static_cast<double>(total - done);
    line += "  about ";
    line += format_fixed(left, 1);
    line += " s left";
  }
  return line;
}

bool stderr_is_terminal() {
#if defined(_WIN32)
  return _isatty(_fileno(stderr)) != 0;
#else
  return isatty(STDERR_FILENO) != 0;
#endif
}

ProgressBar::ProgressBar(std::ostream& out, std::size_t total, bool enabled)
    : out_(out), total_(total), enabled_(enabled) {
  update(0);
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(std::size_t done) {
  if (!enabled_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  // Carriage return, the line, then erase whatever a longer previous line left.
  out_ << '\r' << progress_line(done, total_, elapsed) << "\033[K" << std::flush;
  drawn_ = true;
}

void ProgressBar::finish() {
  if (!drawn_) return;
  out_ << "\r\033[K" << std::flush;
  drawn_ = false;
}

}  // namespace abt::support
