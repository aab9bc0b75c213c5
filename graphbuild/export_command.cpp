#include <motion/bvh.hpp>
#include <motion/files.hpp>
#include <motion/gltf.hpp>

#include "commands.hpp"
#include "motion_output.hpp"

namespace graphbuild {

void add_export_command(CLI::App& app) {
    struct options {
        std::string file, out;
        motion::gltf_options gltf;
    };
    auto opts = std::make_shared<options>();
    auto* cmd = app.add_subcommand(
        "export", "Write a BVH clip as glTF 2.0: a skinned skeleton, a bone mesh and its animation");
    cmd->add_option("file", opts->file, "BVH file")->required();
    cmd->add_option("--out", opts->out, "glTF file to write: .glb (binary) or .gltf (text)")
        ->required()
        ->check([](const std::string& name) {
            return motion::gltf_container_of(name) ? std::string()
                                                   : "expected a name ending in .glb or .gltf";
        });
    add_gltf_options(cmd, opts->gltf);
    cmd->callback([opts] {
        motion::refuse_clobbering({opts->file}, {opts->out});
        const motion::clip c = motion::load_bvh(opts->file);
        motion::output_files outputs;
        add_motion_output(outputs, opts->out, c, opts->gltf);
        outputs.commit();
    });
}

}  // namespace graphbuild
