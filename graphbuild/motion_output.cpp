#include "motion_output.hpp"

#include <motion/bvh.hpp>

namespace graphbuild {
namespace {

/// Numbers in (0, high], as gltf_options::validate takes them.
CLI::Validator above_zero_up_to(double high) {
    const std::string range = "(0, " + CLI::detail::to_string(high) + "]";
    return CLI::Validator(
        [high, range](std::string& text) {
            double value = 0;
            const bool number = CLI::detail::lexical_cast(text, value);
            return number && value > 0 && value <= high ? std::string()
                                                        : "must be in " + range + ", got " + text;
        },
        range);
}

}  // namespace

void add_gltf_options(CLI::App* cmd, motion::gltf_options& options) {
    cmd->add_option("--metres-per-unit", options.metres_per_unit,
                    "glTF output: metres per file unit (default 0.01, centimetres; CMU's BVH: 0.056444)")
        ->check(above_zero_up_to(1e6));
    cmd->add_option("--bone-width", options.bone_width,
                    "glTF output: the bone mesh's width, a fraction of each bone's length (default 0.15)")
        ->check(above_zero_up_to(1));
}

void add_motion_output(motion::output_files& outputs, const std::string& path, const motion::clip& c,
                       const motion::gltf_options& options) {
    if (const auto container = motion::gltf_container_of(path)) {
        motion::gltf_options chosen = options;
        chosen.container = *container;
        outputs.add(path, [&c, chosen](std::ostream& out) { motion::write_gltf(c, out, chosen); });
    } else {
        outputs.add(path, [&c](std::ostream& out) { motion::write_bvh(c, out); });
    }
}

}  // namespace graphbuild
