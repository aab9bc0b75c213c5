#pragma once
// Options that several subcommands share.

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
#include <motion/features.hpp>
#include <motion/input_error.hpp>
#include <motion/metric.hpp>
#include <string>
#include <type_traits>

namespace graphbuild {

/// The metric from --metric, or the built-in default when the option is empty.
inline motion::metric metric_from_option(const std::string& path) {
    return path.empty() ? motion::default_metric() : motion::load_metric(path);
}

/// Numbers in [low, high] of the option's type (T: int, std::uint64_t or double), as CLI::Range,
/// whose message for a text that is no number at all ("Value abc not in range") hid that.
template <class T>
CLI::Validator number_in(T low, T high) {
    const std::string range = "[" + CLI::detail::to_string(low) + ", " + CLI::detail::to_string(high) + "]";
    return CLI::Validator(
        [low, high, range](std::string& text) {
            T value{};
            if (!CLI::detail::lexical_cast(text, value))
                return std::string(std::is_integral_v<T> ? "expected a whole number in "
                                                         : "expected a number in ") +
                       range + ", got " + text;
            return value >= low && value <= high ? std::string() : "must be in " + range + ", got " + text;
        },
        range);
}

/// --seed, a whole number from 0 to 2^64 - 1 as typed: CLI11 alone took -1 and numbers past the
/// range as the largest seed.
inline CLI::Option* add_seed_option(CLI::App* cmd, std::uint64_t& seed, const std::string& description) {
    return cmd->add_option("--seed", seed, description)
        ->check(CLI::Validator(
            [](std::string& text) {
                std::uint64_t value = 0;
                const char* end = text.data() + text.size();
                const auto parsed = std::from_chars(text.data(), end, value);
                if (text.empty() || parsed.ec != std::errc{} || parsed.ptr != end)
                    return "must be a whole number from 0 to 18446744073709551615, got " + text;
                // As read here: CLI11 would read "010" as octal.
                text = std::to_string(value);
                return std::string();
            },
            "SEED"));
}

/// Refuses a whole score matrix that would not fit in a few GiB: the commands that hold one
/// (matrix, build --heatmaps) are for looking at clips, not libraries (build streams its scores).
inline void check_matrix_size(const motion::frame_features& a, const motion::frame_features& b) {
    constexpr double most_pairs = 5e8;  // 2 GB of floats
    const double pairs = static_cast<double>(a.frames) * b.frames;
    if (pairs > most_pairs)
        throw motion::input_error(b.name, "scored against " + a.name + " it makes a matrix of " +
                                              std::to_string(static_cast<long long>(pairs)) +
                                              " frame pairs, more than this command holds (500 million); "
                                              "build streams its scores instead");
}

}  // namespace graphbuild
