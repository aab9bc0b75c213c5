// libFuzzer target for the PATH.json reader (tests/fuzz/fuzz_inputs.hpp); inputs worth keeping
// go into tests/fuzz/path_corpus, which the unit tests replay.

#include <cstdint>
#include <string_view>

#include "fuzz_inputs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    fuzz_inputs::path(std::string_view(reinterpret_cast<const char*>(data), size));
    return 0;
}
