#include <iostream>
#include <motion/bvh.hpp>
#include <motion/files.hpp>
#include <motion/input_error.hpp>
#include <motion/kinematics.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "options.hpp"

namespace graphbuild {

void add_fk_command(CLI::App& app) {
    struct options {
        std::string file;
        int start = 0;
        std::optional<int> end;
        int stride = 1;
        std::string out;
    };
    auto opts = std::make_shared<options>();
    auto* cmd =
        app.add_subcommand("fk", "World positions of every joint and end site, as JSON in the file's units");
    cmd->add_option("file", opts->file, "BVH file")->required();
    cmd->add_option("--start", opts->start, "First frame (default 0)")->check(CLI::NonNegativeNumber);
    cmd->add_option("--end", opts->end, "One past the last frame (default: all frames)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--stride", opts->stride, "Frame step (default 1)")->check(number_in(1, 1'000'000'000));
    cmd->add_option("--out", opts->out, "Write to this file instead of standard output (- too)");
    cmd->callback([opts] {
        if (opts->end && *opts->end < opts->start)
            throw CLI::ValidationError("--end",
                                       "must not be before --start (" + std::to_string(opts->start) + ")");
        motion::refuse_clobbering({opts->file}, {opts->out});
        const motion::clip c = motion::load_bvh(opts->file);
        if (opts->start >= c.frames)
            throw motion::input_error(opts->file, "has " + std::to_string(c.frames) + " frames; --start " +
                                                      std::to_string(opts->start) + " is past them");
        const int end = std::min(opts->end.value_or(c.frames), c.frames);
        const motion::world_motion m = motion::forward_kinematics(c);
        nlohmann::ordered_json j;
        j["joints"] = nlohmann::ordered_json::array();
        j["parents"] = nlohmann::ordered_json::array();
        for (const auto& p : c.skeleton.points) {
            j["joints"].push_back(p.name);
            j["parents"].push_back(p.parent);
        }
        j["frame_time"] = c.frame_time;
        j["frame_indices"] = nlohmann::ordered_json::array();
        j["frames"] = nlohmann::ordered_json::array();
        // In 64 bits: a stride near the largest int must not wrap the frame number around.
        for (std::int64_t f = opts->start; f < end; f += opts->stride) {
            j["frame_indices"].push_back(f);
            nlohmann::ordered_json frame = nlohmann::ordered_json::array();
            for (const auto& p : m.positions_at(static_cast<int>(f))) frame.push_back({p.x(), p.y(), p.z()});
            j["frames"].push_back(std::move(frame));
        }
        motion::output_files outputs;
        outputs.add(opts->out.empty() ? "-" : opts->out, [&](std::ostream& out) { out << j.dump() << "\n"; });
        outputs.commit();
    });
}

}  // namespace graphbuild
