#pragma once
// Progress of long runs on standard error: a bar with an ETA on a terminal, plain lines in logs.

#include <chrono>
#include <cstdint>
#include <string>

namespace graphbuild {

class progress_reporter {
  public:
    /// `quiet` prints nothing at all.
    progress_reporter(std::string label, bool quiet);
    void update(std::uint64_t done, std::uint64_t total);
    /// Ends the bar's line (a no-op for plain lines).
    void finish();

  private:
    std::string label_;
    bool quiet_;
    bool terminal_;
    std::chrono::steady_clock::time_point start_, last_;
    int last_tenth_ = -1;
    bool drew_ = false;
};

}  // namespace graphbuild
