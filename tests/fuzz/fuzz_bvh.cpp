// libFuzzer target for the BVH parser: any input must parse or throw input_error, never crash.
// Build with -DMOTION_FUZZ=ON and clang; inputs worth keeping go into tests/fuzz/corpus.

#include <motion/bvh.hpp>
#include <motion/input_error.hpp>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        motion::parse_bvh(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
    } catch (const motion::input_error&) {
    }
    return 0;
}
