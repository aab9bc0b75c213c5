#include <algorithm>
#include <motion/work_share.hpp>

namespace motion {

std::vector<work_range> deal_by_cost(std::size_t count, const std::function<std::uint64_t(std::size_t)>& cost,
                                     int parts) {
    parts = std::max(parts, 1);
    std::uint64_t total = 0;
    for (std::size_t k = 0; k < count; ++k) total += cost(k);
    std::vector<work_range> out(static_cast<std::size_t>(parts));
    // Part p's run starts at the first piece whose middle lies at or past p / parts of the total
    // cost, in doubles: their products cannot overflow, and they round alike on every rank.
    std::size_t part = 1;
    std::uint64_t before = 0;
    for (std::size_t k = 0; k < count && part < out.size(); ++k) {
        const std::uint64_t here = cost(k);
        while (part < out.size() &&
               static_cast<double>(2 * before + here) * static_cast<double>(out.size()) >=
                   2.0 * static_cast<double>(part) * static_cast<double>(total))
            out[part++].begin = k;
        before += here;
    }
    for (; part < out.size(); ++part) out[part].begin = count;
    for (std::size_t p = 0; p < out.size(); ++p) out[p].end = p + 1 < out.size() ? out[p + 1].begin : count;
    return out;
}

double work_imbalance(const std::vector<work_range>& parts,
                      const std::function<std::uint64_t(std::size_t)>& cost) {
    std::uint64_t largest = 0, total = 0;
    for (const auto& part : parts) {
        std::uint64_t sum = 0;
        for (std::size_t k = part.begin; k < part.end; ++k) sum += cost(k);
        largest = std::max(largest, sum);
        total += sum;
    }
    return total == 0 ? 1.0
                      : static_cast<double>(largest) * static_cast<double>(parts.size()) /
                            static_cast<double>(total);
}

}  // namespace motion
