// make_walks: writes a small set of procedural walk clips (BVH) for demos and tests.
//
//   make_walks OUT_DIR [--seconds S] [--fps F]

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <motion/bvh.hpp>
#include <motion/input_error.hpp>

#include "procedural_walk.hpp"

int main(int argc, char** argv) {
    CLI::App app{"Write procedural demo walks as BVH files"};
    std::string out_dir;
    double seconds = 6;
    double fps = 30;
    app.add_option("out_dir", out_dir, "Folder for the BVH files (created if missing)")->required();
    app.add_option("--seconds", seconds, "Length of each clip")->check(CLI::PositiveNumber);
    app.add_option("--fps", fps, "Frame rate")->check(CLI::Range(1.0, 1000.0));
    CLI11_PARSE(app, argc, argv);

    struct named_style {
        const char* name;
        walkgen::walk_style style;
    };
    const std::vector<named_style> styles{
        {"walk_normal", {.speed = 1.3, .step_length = 0.65}},
        {"walk_brisk", {.speed = 1.7, .step_length = 0.8, .arm_swing = 35, .bounce = 4}},
        {"walk_slow", {.speed = 0.8, .step_length = 0.5, .arm_swing = 12, .bounce = 2}},
        {"walk_turn_left", {.speed = 1.2, .step_length = 0.6, .turn_rate = 20}},
        {"walk_turn_right", {.speed = 1.2, .step_length = 0.6, .turn_rate = -20}},
    };
    try {
        std::filesystem::create_directories(out_dir);
        for (auto [name, style] : styles) {
            style.seconds = seconds;
            style.fps = fps;
            const auto path = std::filesystem::path(out_dir) / (std::string(name) + ".bvh");
            motion::save_bvh(walkgen::make_walk(style, name), path);
            std::cout << path.string() << "\n";
        }
    } catch (const std::exception& e) {
        std::cerr << "make_walks: error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
