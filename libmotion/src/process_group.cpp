#include <map>
#include <motion/graph_builder.hpp>
#include <motion/input_error.hpp>
#include <motion/process_group.hpp>
#include <motion/settings_error.hpp>
#include <new>
#include <optional>

#include "byte_stream.hpp"

namespace motion {
namespace {

class alone final : public process_group {
  public:
    int rank() const override { return 0; }
    int size() const override { return 1; }
    void gather(std::string bytes, const std::function<void(int, std::string&)>& receive) override {
        receive(0, bytes);
    }
    std::string broadcast(const std::string& bytes) override { return bytes; }
    void abort(int) override {}
};

/// The exception in flight, as a kind and a message.
std::pair<failure_kind, std::string> describe_current_exception() {
    try {
        throw;
    } catch (const settings_error& e) {
        return {failure_kind::settings, e.what()};
    } catch (const input_error& e) {
        return {failure_kind::input, e.what()};
    } catch (const build_error& e) {
        return {failure_kind::input, e.what()};
    } catch (const group_error& e) {
        return {e.kind(), e.what()};
    } catch (const std::bad_alloc&) {
        return {failure_kind::memory, "out of memory"};
    } catch (const std::exception& e) {
        return {failure_kind::other, e.what()};
    } catch (...) {
        return {failure_kind::other, "an unknown exception"};
    }
}

/// What went wrong on a rank: what a rank tells rank 0 before its part, and rank 0 every rank
/// before its result (nothing when all went well).
struct failure {
    failure_kind kind = failure_kind::other;
    std::string message;
};

failure current_failure() {
    auto [kind, message] = describe_current_exception();
    return {kind, std::move(message)};
}

void write_status(byte_writer& out, const std::optional<failure>& status) {
    out.value(static_cast<std::uint8_t>(status ? 1 + static_cast<int>(status->kind) : 0));
    if (status) out.text(status->message);
}

std::optional<failure> read_status(byte_reader& in) {
    const auto code = in.value<std::uint8_t>();
    if (code == 0) return std::nullopt;
    return failure{static_cast<failure_kind>(code - 1), in.text()};
}

/// The failures of the ranks (one entry per rank) as one, each distinct error once with its
/// ranks, the kind the first failing rank's; nothing when none failed.
std::optional<failure> combined_failures(const std::vector<std::optional<failure>>& statuses) {
    std::map<std::string, std::vector<int>> ranks_of;  // message -> ranks
    std::vector<std::string> order;
    std::optional<failure> first;
    for (int r = 0; r < static_cast<int>(statuses.size()); ++r) {
        if (!statuses[r]) continue;
        if (!first) first = failure{statuses[r]->kind, ""};
        if (!ranks_of.contains(statuses[r]->message)) order.push_back(statuses[r]->message);
        ranks_of[statuses[r]->message].push_back(r);
    }
    for (const auto& message : order) {
        const auto& ranks = ranks_of[message];
        std::string who;
        if (ranks.size() == statuses.size()) {
            who = "every rank";
        } else {
            who = ranks.size() == 1 ? "rank " : "ranks ";
            for (std::size_t k = 0; k < ranks.size(); ++k) who += (k ? ", " : "") + std::to_string(ranks[k]);
        }
        first->message += (first->message.empty() ? "" : "; ") + who + ": " + message;
    }
    return first;
}

}  // namespace

process_group& single_process() {
    static alone group;
    return group;
}

std::string gather_checked(process_group& group, const std::function<std::string()>& part,
                           const std::function<void(int, std::string&)>& take,
                           const std::function<std::string()>& finish) {
    if (group.size() == 1) {
        std::string mine = part();
        take(0, mine);
        return finish();
    }
    // A rank sends its status, then its part: rank 0 takes parts only while every rank went well.
    std::string mine;
    try {
        std::string bytes = part();
        byte_writer out;
        write_status(out, std::nullopt);
        mine = std::move(out).bytes() + bytes;
    } catch (...) {
        byte_writer out;
        write_status(out, current_failure());
        mine = std::move(out).bytes();
    }
    std::vector<std::optional<failure>> statuses;
    bool failed = false;
    std::optional<failure> taking;  // rank 0's own failure while it takes the parts
    group.gather(std::move(mine), [&](int rank, std::string& bytes) {
        byte_reader in(bytes);
        statuses.push_back(read_status(in));
        failed = failed || statuses.back();
        if (failed || taking) return;
        bytes.erase(0, in.consumed());
        try {
            take(rank, bytes);
        } catch (...) {
            taking = current_failure();  // a part rank 0 cannot take: the job's error, not the rank's
        }
    });
    std::string verdict;  // on rank 0: the status, then the result
    if (group.rank() == 0) {
        std::optional<failure> verdict_status = combined_failures(statuses);
        if (!verdict_status) verdict_status = taking;
        std::string result;
        if (!verdict_status) {
            try {
                result = finish();
            } catch (...) {
                // The job's own error, found once every part is in (not any one rank's).
                verdict_status = current_failure();
            }
        }
        byte_writer out;
        write_status(out, verdict_status);
        verdict = std::move(out).bytes() + result;
    }
    const std::string shared = group.broadcast(verdict);
    byte_reader in(shared);
    if (const auto status = read_status(in)) throw group_error(status->message, status->kind);
    return shared.substr(in.consumed());
}

void run_checked(process_group& group, const std::function<void()>& work) {
    gather_checked(
        group,
        [&] {
            work();
            return std::string();
        },
        [](int, std::string&) {}, [] { return std::string(); });
}

}  // namespace motion
