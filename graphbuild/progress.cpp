#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace graphbuild {

progress_reporter::progress_reporter(std::string label, bool quiet)
    : label_(std::move(label)),
      quiet_(quiet),
      terminal_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void progress_reporter::update(std::uint64_t done, std::uint64_t total) {
    if (quiet_ || total == 0) return;
    const auto now = std::chrono::steady_clock::now();
    const double fraction = static_cast<double>(done) / static_cast<double>(total);
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (terminal_) {
        if (now - last_ < std::chrono::milliseconds(100) && done < total) return;
        last_ = now;
        constexpr int width = 30;
        const int filled = static_cast<int>(fraction * width);
        const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
        std::fprintf(stderr, "\r%s [%.*s%*s] %3.0f%%  ETA %4.0f s", label_.c_str(), filled,
                     "##############################", width - filled, "", 100 * fraction, eta);
        drew_ = true;
    } else {
        const int tenth = static_cast<int>(fraction * 10);
        if (tenth == last_tenth_) return;
        last_tenth_ = tenth;
        std::fprintf(stderr, "%s: %3d%% (%.1f s)\n", label_.c_str(), tenth * 10, elapsed);
    }
    std::fflush(stderr);
}

void progress_reporter::finish() {
    if (drew_) std::fputc('\n', stderr);
    drew_ = false;
}

}  // namespace graphbuild
