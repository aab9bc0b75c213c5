// Every input the fuzzers kept, replayed through the same code (tests/fuzz/fuzz_inputs.hpp):
// under the sanitizers in CI, each must read or be refused with an input_error.

#include <catch2/catch.hpp>
#include <filesystem>
#include <functional>

#include "fuzz_inputs.hpp"
#include "test_data.hpp"

namespace {

int replay(const std::string& corpus, const std::function<void(std::string_view)>& exercise) {
    int inputs = 0;
    for (const auto& entry :
         std::filesystem::directory_iterator(std::filesystem::path(MOTION_FUZZ_DIR) / corpus)) {
        INFO(entry.path().string());
        exercise(test_data::read_text(entry.path()));
        ++inputs;
    }
    return inputs;
}

}  // namespace

TEST_CASE("every kept metric.json input reads or gets an input_error", "[fuzz][metric]") {
    CHECK(replay("metric_corpus", fuzz_inputs::metric) > 10);
}

TEST_CASE("every kept graph JSON input reads, summarizes and walks, or gets an input_error",
          "[fuzz][graph]") {
    CHECK(replay("graph_corpus", fuzz_inputs::graph) > 10);
}

TEST_CASE("every kept votes and plan input reads or gets an input_error", "[fuzz][perceptual]") {
    CHECK(replay("votes_corpus", fuzz_inputs::votes) > 10);
}

TEST_CASE("every kept PATH.json input reads and is walked, or gets an input_error", "[fuzz][path]") {
    CHECK(replay("path_corpus", fuzz_inputs::path) > 10);
}
