#pragma once
// Ranks of a job simulated by threads of one process (a process_group each), for the tests and
// the cluster benchmark: what MPI's ranks would compute and send, without MPI.

#include <barrier>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <motion/process_group.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

/// Ranks as threads of one process, meeting at a barrier for each collective call. Catch's
/// assertions are for the test's own thread: the ranks record, the test checks after.
class thread_team {
  public:
    explicit thread_team(int size) : size_(size), slots_(size), sent_(size) {}

    /// Bytes each rank has sent to rank 0 so far (its gathered parts; rank 0's own count too).
    const std::vector<std::uint64_t>& bytes_sent() const { return sent_; }

    /// Runs work(group) on every rank at once; the exceptions that escape, per rank.
    std::vector<std::exception_ptr> run(const std::function<void(motion::process_group&)>& work) {
        std::vector<std::exception_ptr> escaped(size_);
        meet_ = std::make_unique<std::barrier<>>(size_);  // a run's own: ranks that end leave it
        std::vector<std::thread> ranks;
        for (int r = 0; r < size_; ++r)
            ranks.emplace_back([&, r] {
                member group(*this, r);
                try {
                    work(group);
                } catch (...) {
                    escaped[r] = std::current_exception();
                }
                meet_->arrive_and_drop();  // a rank that threw early: the others fail rather than wait
            });
        for (auto& t : ranks) t.join();
        return escaped;
    }

  private:
    class member final : public motion::process_group {
      public:
        member(thread_team& team, int rank) : team_(team), rank_(rank) {}
        int rank() const override { return rank_; }
        int size() const override { return team_.size_; }
        void gather(std::string bytes, const std::function<void(int, std::string&)>& receive) override {
            team_.sent_[rank_] += bytes.size();
            team_.slots_[rank_] = std::move(bytes);
            team_.meet_->arrive_and_wait();
            if (rank_ == 0)
                for (int r = 0; r < team_.size_; ++r) {
                    receive(r, team_.slots_[r]);
                    team_.slots_[r] = {};
                }
            team_.meet_->arrive_and_wait();
        }
        std::string broadcast(const std::string& bytes) override {
            if (rank_ == 0) team_.shared_ = bytes;
            team_.meet_->arrive_and_wait();
            std::string out = team_.shared_;
            team_.meet_->arrive_and_wait();
            return out;
        }
        void abort(int) override { throw std::logic_error("a rank aborted the job"); }

      private:
        thread_team& team_;
        int rank_;
    };

    int size_;
    std::unique_ptr<std::barrier<>> meet_;
    std::vector<std::string> slots_;
    std::vector<std::uint64_t> sent_;
    std::string shared_;
};
