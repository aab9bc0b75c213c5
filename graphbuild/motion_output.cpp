#include "motion_output.hpp"

#include <motion/bvh.hpp>

namespace graphbuild {

void add_gltf_options(CLI::App* cmd, motion::gltf_options& options) {
    cmd->add_option("--metres-per-unit", options.metres_per_unit,
                    "glTF output: metres per file unit (default 0.01, centimetres; CMU's BVH: 0.056444)")
        ->check(CLI::Range(1e-9, 1e6));
    cmd->add_option("--bone-width", options.bone_width,
                    "glTF output: the bone mesh's width, a fraction of each bone's length (default 0.15)")
        ->check(CLI::Range(1e-3, 1.0));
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
