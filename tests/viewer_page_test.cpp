// The viewer page's data (motions.js) against the motions, the log and the graph it was given,
// and its refusals. (tests/browser/viewer_test.mjs plays the page in Chromium.)

#include <catch2/catch.hpp>
#include <filesystem>
#include <motion/bvh.hpp>
#include <motion/files.hpp>
#include <motion/graph_builder.hpp>
#include <motion/input_error.hpp>
#include <motion/kinematics.hpp>
#include <motion/resample.hpp>
#include <motion/settings_error.hpp>
#include <motion/synthesis.hpp>
#include <motion/viewer_page.hpp>
#include <nlohmann/json.hpp>

#include "test_data.hpp"

namespace {

nlohmann::json page_data(const std::filesystem::path& folder) {
    std::string text = motion::read_text_file(folder / "motions.js");
    const std::string prefix = "window.VIEWER = ";
    REQUIRE(text.starts_with(prefix));
    return nlohmann::json::parse(text.substr(prefix.size(), text.rfind(';') - prefix.size()));
}

}  // namespace

TEST_CASE("the viewer page holds each motion from the origin, the walk's log and the graph's transitions",
          "[viewer][data]") {
    std::vector<motion::clip> clips;
    for (const char* name :
         {"dataset-2_walk_normal_004", "dataset-2_walk_normal_005", "dataset-2_walk_normal_006"})
        clips.push_back(motion::load_bvh(
            test_data::file(std::string("locomotion/bandai_namco_2_normal/") + name + ".bvh")));
    const auto built = motion::build_motion_graph(clips, motion::default_metric(), {});
    std::vector<motion::clip> at_rate;
    for (const auto& c : clips) at_rate.push_back(motion::at_rate(c, built.graph.scoring_metric.fps));
    motion::synthesis_settings settings;
    settings.seconds = 8;
    const auto walk = motion::synthesize(built.graph, at_rate, settings);

    const auto folder = std::filesystem::temp_directory_path() / "motion_viewer_page_test";
    std::filesystem::remove_all(folder);
    motion::viewer_contents contents{{walk.motion, clips[1]}, walk.log, "walk.log.json", built.graph};
    motion::write_viewer_page(contents, folder, {});
    for (const char* file : {"index.html", "viewer.js", "viewer.css", "three.min.js", "motions.js"})
        CHECK(std::filesystem::is_regular_file(folder / file));
    const auto page = page_data(folder);

    REQUIRE(page["motions"].size() == 2);
    for (std::size_t k = 0; k < 2; ++k) {
        const motion::clip& c = contents.motions[k];
        const auto& m = page["motions"][k];
        const int frames = m["frames"], points = m["points"], pelvis = m["pelvis"];
        CHECK(m["name"] == c.name);
        CHECK(frames == motion::at_rate(c, 30.0).frames);
        REQUIRE(m["positions"].size() == static_cast<std::size_t>(frames) * points * 3);
        const auto at = [&](int f, int p, int axis) {
            return m["positions"][3 * (f * points + p) + axis].get<double>();
        };
        // From the origin: the first frame's pelvis above it; the way it goes kept, in length units.
        CHECK(at(0, pelvis, 0) == Approx(0).margin(1e-3));
        CHECK(at(0, pelvis, 2) == Approx(0).margin(1e-3));
        const motion::clip drawn = motion::at_rate(c, 30.0);
        const motion::world_motion fk = motion::forward_kinematics(drawn);
        const int skeleton_pelvis = motion::find_pelvis(drawn);
        const double unit = motion::auto_length_unit(drawn.skeleton, skeleton_pelvis);
        const Eigen::Vector3d travel =
            (fk.positions_at(frames - 1)[skeleton_pelvis] - fk.positions_at(0)[skeleton_pelvis]) / unit;
        CHECK(at(frames - 1, pelvis, 0) == Approx(travel.x()).margin(2e-3));
        CHECK(at(frames - 1, pelvis, 2) == Approx(travel.z()).margin(2e-3));
        CHECK(std::hypot(travel.x(), travel.z()) > 1);  // it walks: the check above means something
    }

    // The log: every segment, in seconds, with its clips' names.
    REQUIRE(page["log"].size() == walk.log.segments.size());
    for (std::size_t k = 0; k < walk.log.segments.size(); ++k) {
        const auto& s = walk.log.segments[k];
        CHECK(page["log"][k]["from"] == built.graph.clips[s.from_clip].name);
        CHECK(page["log"][k]["begin"].get<double>() == Approx(s.output_begin * walk.log.frame_time));
        CHECK(page["log"][k]["end"].get<double>() == Approx(s.output_end * walk.log.frame_time));
        CHECK(page["log"][k]["kind"] == (s.kind == motion::edge_kind::clip ? "clip"
                                         : s.bridge                        ? "bridge"
                                                                           : "transition"));
    }

    // The graph: transitions counted clip by clip, and coverage in [0, 1].
    const auto& graph = page["graph"];
    int counted = 0;
    for (std::size_t a = 0; a < clips.size(); ++a)
        for (std::size_t b = 0; b < clips.size(); ++b) {
            int expected = 0;
            for (const auto& t : built.graph.transitions)
                expected += t.candidate.from_clip == static_cast<int>(a) &&
                            t.candidate.to_clip == static_cast<int>(b);
            CHECK(graph["transitions"][a][b] == expected);
            counted += expected;
        }
    CHECK(counted == static_cast<int>(built.graph.transitions.size()));
    for (const auto& share : graph["coverage"]) {
        CHECK(share.get<double>() > 0.5);
        CHECK(share.get<double>() <= 1);
    }

    // Refused, with nothing written: no motions, a log without its graph, a log naming a clip the
    // graph has not, a log of another walk than the first motion, not three.js.
    const auto refused = folder / "refused";
    CHECK_THROWS_AS(motion::write_viewer_page({}, refused, {}), motion::settings_error);
    motion::viewer_contents no_graph = contents;
    no_graph.graph.reset();
    CHECK_THROWS_MATCHES(
        motion::write_viewer_page(no_graph, refused, {}), motion::input_error,
        Catch::Matchers::Message("walk.log.json: is a walk's log: the viewer needs the graph it walked too"));
    motion::viewer_contents other = contents;
    other.log->segments[0].from_clip = 7;
    CHECK_THROWS_MATCHES(
        motion::write_viewer_page(other, refused, {}), motion::input_error,
        Catch::Matchers::Message("walk.log.json: segments[0]: clip 7 is not one of the graph's 3"));
    motion::viewer_contents swapped = contents;
    std::swap(swapped.motions[0], swapped.motions[1]);
    CHECK_THROWS_WITH(motion::write_viewer_page(swapped, refused, {}),
                      Catch::Matchers::Contains("the log belongs to the first motion"));
    CHECK_THROWS_AS(motion::write_viewer_page(contents, refused, {.three_js = folder / "motions.js"}),
                    motion::input_error);
    CHECK(!std::filesystem::exists(refused));
    std::filesystem::remove_all(folder);
}
