// Progress bars and progress lines.
#include "cli/progress.h"

#include <unistd.h>

#include <algorithm>

namespace exvis::cli {

Progress::Progress(std::string label, int total, std::FILE* out)
    : label_(std::move(label)),
      total_(std::max(total, 1)),
      out_(out),
      terminal_(::isatty(::fileno(out)) != 0),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { finish(); }

void Progress::update(int done, const std::string& item) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (terminal_) {
    constexpr int kWidth = 28;
    const int filled = kWidth * std::min(done, total_) / total_;
    std::string bar(static_cast<size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(out_, "\r%s [%s] %d/%d %.1fs %-40.40s", label_.c_str(), bar.c_str(), done, total_,
                 elapsed, item.c_str());
  } else {
    std::fprintf(out_, "%s %d/%d %s\n", label_.c_str(), done, total_, item.c_str());
  }
  std::fflush(out_);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (terminal_) std::fprintf(out_, "\n");
}

}  // namespace exvis::cli
