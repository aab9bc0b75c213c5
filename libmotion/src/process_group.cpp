#include <map>
#include <motion/graph_builder.hpp>
#include <motion/input_error.hpp>
#include <motion/process_group.hpp>
#include <motion/settings_error.hpp>
#include <new>

#include "byte_stream.hpp"

namespace motion {
namespace {

class alone final : public process_group {
  public:
    int rank() const override { return 0; }
    int size() const override { return 1; }
    std::vector<std::string> gather(const std::string& bytes) override { return {bytes}; }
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

/// A rank's status: "" when it went well, else its kind as one byte and its message.
std::string failure_status() {
    const auto [kind, message] = describe_current_exception();
    return static_cast<char>('0' + static_cast<int>(kind)) + message;
}

/// The failures of `statuses` (one per rank) as one message, each distinct error once with its
/// ranks; empty when none failed.
std::pair<failure_kind, std::string> combined_failures(const std::vector<std::string>& statuses) {
    std::map<std::string, std::vector<int>> ranks_of;  // message -> ranks
    std::vector<std::string> order;
    failure_kind first = failure_kind::other;
    for (int r = 0; r < static_cast<int>(statuses.size()); ++r) {
        if (statuses[r].empty()) continue;
        const std::string message = statuses[r].substr(1);
        if (order.empty()) first = static_cast<failure_kind>(statuses[r][0] - '0');
        if (!ranks_of.contains(message)) order.push_back(message);
        ranks_of[message].push_back(r);
    }
    std::string text;
    for (const auto& message : order) {
        const auto& ranks = ranks_of[message];
        std::string who;
        if (ranks.size() == statuses.size() && ranks.size() > 1) {
            who = "every rank";
        } else {
            who = ranks.size() == 1 ? "rank " : "ranks ";
            for (std::size_t k = 0; k < ranks.size(); ++k) who += (k ? ", " : "") + std::to_string(ranks[k]);
        }
        text += (text.empty() ? "" : "; ") + who + ": " + message;
    }
    return {first, text};
}

}  // namespace

process_group& single_process() {
    static alone group;
    return group;
}

std::string gather_checked(process_group& group, const std::function<std::string()>& part,
                           const std::function<std::string(std::vector<std::string>&)>& finish) {
    if (group.size() == 1) {
        std::vector<std::string> parts{part()};
        return finish(parts);
    }
    // A rank sends its status before its part, so that rank 0 can finish only when all went well.
    std::string mine;
    try {
        byte_writer out;
        out.text("");
        out.text(part());
        mine = std::move(out).bytes();
    } catch (...) {
        byte_writer out;
        out.text(failure_status());
        mine = std::move(out).bytes();
    }
    std::vector<std::string> gathered = group.gather(mine);
    std::string verdict;  // on rank 0: "" and the result, or the combined failure
    if (group.rank() == 0) {
        std::vector<std::string> statuses, parts;
        for (const auto& bytes : gathered) {
            byte_reader in(bytes);
            statuses.push_back(in.text());
            parts.push_back(statuses.back().empty() ? in.text() : std::string());
        }
        gathered.clear();
        auto [kind, failures] = combined_failures(statuses);
        byte_writer out;
        if (failures.empty()) {
            try {
                std::string result = finish(parts);
                out.text("");
                out.text(result);
            } catch (const group_error& e) {
                // Already about the ranks (e.g. that they differ): told as it is.
                out.text(static_cast<char>('0' + static_cast<int>(e.kind())) + std::string(e.what()));
            } catch (...) {
                std::vector<std::string> own(static_cast<std::size_t>(group.size()));
                own[0] = failure_status();
                out.text(own[0].substr(0, 1) + combined_failures(own).second);
            }
        } else {
            out.text(static_cast<char>('0' + static_cast<int>(kind)) + failures);
        }
        verdict = std::move(out).bytes();
    }
    const std::string shared = group.broadcast(verdict);
    byte_reader in(shared);
    const std::string status = in.text();
    if (!status.empty()) throw group_error(status.substr(1), static_cast<failure_kind>(status[0] - '0'));
    return in.text();
}

void run_checked(process_group& group, const std::function<void()>& work) {
    gather_checked(
        group,
        [&] {
            work();
            return std::string();
        },
        [](std::vector<std::string>&) { return std::string(); });
}

}  // namespace motion
