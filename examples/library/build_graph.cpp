// build_graph: the library from a folder of BVH clips to a motion graph and a walk through it,
// as docs/library.md walks through it.
//
//   build_graph CLIPS_FOLDER OUT_FOLDER

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <motion/bvh.hpp>
#include <motion/graph_builder.hpp>
#include <motion/graph_io.hpp>
#include <motion/input_error.hpp>
#include <motion/path_search.hpp>
#include <motion/resample.hpp>
#include <motion/settings_error.hpp>
#include <motion/synthesis.hpp>

int main(int argc, char** argv) {
    if (argc != 3) {
        std::cerr << "usage: build_graph CLIPS_FOLDER OUT_FOLDER\n";
        return 2;
    }
    const std::filesystem::path folder = argv[1], out = argv[2];
    try {
        // Clips of one skeleton, in a stable order: the graph's clip numbers follow it.
        std::vector<std::filesystem::path> files;
        for (const auto& entry : std::filesystem::directory_iterator(folder))
            if (entry.path().extension() == ".bvh") files.push_back(entry.path());
        std::sort(files.begin(), files.end());
        std::vector<motion::clip> clips;
        for (const auto& file : files) {
            clips.push_back(motion::load_bvh(file));  // throws motion::input_error with file:line:column
            clips.back().source = file.string();      // where a player finds the clip again
        }

        // The metric scores frame pairs; the settings say how to pick transitions from them.
        const motion::metric metric = motion::default_metric();  // or motion::load_metric("metric.json")
        motion::graph_build_settings settings;
        settings.node_spacing_seconds = 0.4;  // fewer, longer stretches of each clip
        settings.min_coverage = 80;           // fail rather than lose a fifth of the motion

        const motion::graph_build_result built = motion::build_motion_graph(clips, metric, settings);
        const motion::graph_build_report& report = built.report;
        std::cout << report.pruning.transitions_kept << " transitions (" << report.bridges << " bridges), "
                  << report.clips_kept() << " of " << report.clips.size() << " clips, "
                  << report.frame_coverage_percent() << " % of the frames\n";
        for (const auto& c : report.clips)
            if (!c.kept()) std::cout << "lost: " << c.name << "\n";

        std::filesystem::create_directories(out);
        motion::save_graph_json({built.graph, settings, report}, out / "graph.json");

        // A walk plays the clips at the metric's rate: ten seconds, from the node seed 7 picks, feet
        // held where they are planted.
        std::vector<motion::clip> at_rate;
        for (const auto& c : clips) at_rate.push_back(motion::at_rate(c, metric.fps));
        motion::synthesis_settings walk;
        walk.seconds = 10;
        walk.seed = 7;
        motion::save_bvh(motion::synthesize(built.graph, at_rate, walk).motion, out / "walk.bvh");

        // A walk that follows a path on the floor, in the clips' units: 3 m ahead, then a turn.
        const motion::floor_path path{{0, 0}, {0, 300}, {150, 450}};
        const motion::path_result followed = motion::follow_path(built.graph, at_rate, path, {});
        motion::save_bvh(followed.walk.motion, out / "path.bvh");
        std::cout << "followed the path for " << followed.walk.log.frames * followed.walk.log.frame_time
                  << " s, " << followed.mean_distance << " from it on average\n";
        std::cout << "wrote " << (out / "graph.json").string() << ", " << (out / "walk.bvh").string()
                  << " and " << (out / "path.bvh").string() << "\n";
    } catch (const motion::input_error& e) {  // a bad file: names it
        std::cerr << "build_graph: " << e.what() << "\n";
        return 1;
    } catch (const motion::settings_error& e) {  // a setting out of range: names the field
        std::cerr << "build_graph: settings: " << e.what() << "\n";
        return 1;
    } catch (const motion::build_error& e) {  // no graph worth having; e.report() says what was lost
        std::cerr << "build_graph: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
