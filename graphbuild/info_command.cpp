#include <iomanip>
#include <iostream>
#include <motion/bvh.hpp>
#include <motion/kinematics.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "inputs.hpp"

namespace graphbuild {

void add_info_command(CLI::App& app) {
    struct options {
        std::vector<std::string> files;
        bool json = false;
    };
    auto opts = std::make_shared<options>();
    auto* cmd = app.add_subcommand(
        "info", "Describe BVH files: joints, end sites, frames, rate, pelvis, length unit");
    cmd->add_option("files", opts->files, "BVH files, folders searched for .bvh files, or @LIST files")
        ->required();
    cmd->add_flag("--json", opts->json, "Print a JSON array, one object per file");
    cmd->callback([opts] {
        // Every file is read before anything is printed, so a bad file gives an error and no output.
        nlohmann::ordered_json all = nlohmann::ordered_json::array();
        for (const auto& path : clip_files(opts->files)) {
            const std::string file = path.string();
            const motion::clip c = motion::load_bvh(path);
            const int pelvis = motion::find_pelvis(c);
            nlohmann::ordered_json j;
            j["file"] = file;
            j["name"] = c.name;
            j["joints"] = c.skeleton.joint_count();
            j["end_sites"] = c.skeleton.end_site_count();
            j["channels"] = c.skeleton.channel_count();
            j["frames"] = c.frames;
            j["frame_time"] = c.frame_time;
            j["fps"] = c.fps();
            j["duration"] = c.duration();
            j["root"] = c.skeleton.points[0].name;
            j["pelvis"] = c.skeleton.points[pelvis].name;
            j["length_unit"] = motion::auto_length_unit(c.skeleton, pelvis);
            all.push_back(std::move(j));
        }
        if (opts->json) {
            std::cout << all.dump(2) << "\n";
            return;
        }
        for (const auto& j : all) {
            std::cout << j["file"].get<std::string>() << "\n"
                      << "  joints       " << j["joints"] << "\n"
                      << "  end sites    " << j["end_sites"] << "\n"
                      << "  channels     " << j["channels"] << "\n"
                      << "  frames       " << j["frames"] << "\n"
                      << "  frame time   " << j["frame_time"].get<double>() << " s\n"
                      << "  fps          " << std::setprecision(6) << j["fps"].get<double>() << "\n"
                      << "  duration     " << j["duration"].get<double>() << " s\n"
                      << "  root         " << j["root"].get<std::string>() << "\n"
                      << "  pelvis       " << j["pelvis"].get<std::string>() << "\n"
                      << "  length unit  " << j["length_unit"].get<double>() << " file units (auto)\n";
        }
    });
}

}  // namespace graphbuild
