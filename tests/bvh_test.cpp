// Reading and writing BVH: every shared file, round trips, the channel conventions.

#include <catch2/catch.hpp>
#include <motion/bvh.hpp>
#include <motion/kinematics.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "test_data.hpp"

namespace {

/// Counts read from the text with plain string searches, independent of the parser.
struct text_counts {
    int joints = 0;
    int end_sites = 0;
    int frames_header = 0;
    int data_lines = 0;
    double frame_time = 0;
};

text_counts count_text(const std::string& text) {
    text_counts counts;
    std::istringstream lines(text);
    std::string line;
    bool in_motion = false;
    static const std::regex joint_line(R"(^\s*(ROOT|JOINT)\s+\S+)");
    static const std::regex end_line(R"(^\s*End\s+Site)");
    while (std::getline(lines, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (in_motion) {
            if (line.find_first_not_of(" \t") != std::string::npos) ++counts.data_lines;
        } else if (std::regex_search(line, joint_line)) {
            ++counts.joints;
        } else if (std::regex_search(line, end_line)) {
            ++counts.end_sites;
        } else if (line.rfind("Frames:", 0) == 0) {
            counts.frames_header = std::stoi(line.substr(7));
        } else if (line.rfind("Frame Time:", 0) == 0) {
            counts.frame_time = std::stod(line.substr(11));
            in_motion = true;
        }
    }
    return counts;
}

double quaternion_distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
    return std::min((a.coeffs() - b.coeffs()).cwiseAbs().maxCoeff(),
                    (a.coeffs() + b.coeffs()).cwiseAbs().maxCoeff());
}

}  // namespace

TEST_CASE("every shared BVH file reads with the joint, end site and frame counts its text shows",
          "[bvh][data]") {
    const auto files = test_data::all_bvh_files();
    REQUIRE(files.size() == 133);  // the count the data README states
    for (const auto& path : files) {
        INFO(path.string());
        const auto expected = count_text(test_data::read_text(path));
        const motion::clip c = motion::load_bvh(path);
        CHECK(c.skeleton.joint_count() == expected.joints);
        CHECK(c.skeleton.end_site_count() == expected.end_sites);
        CHECK(c.frames == expected.frames_header);
        CHECK(c.frames == expected.data_lines);
        CHECK(c.frame_time == Approx(expected.frame_time).epsilon(1e-12));
        CHECK(c.name == path.stem().string());
    }
}

TEST_CASE("the documented skeletons read as documented", "[bvh][data]") {
    SECTION("Bandai Namco: 22 joints, 6 channels each, a static root above Hips") {
        const auto c =
            motion::load_bvh(test_data::file("walk_styles/bandai_namco_1/dataset-1_walk_active_001.bvh"));
        CHECK(c.skeleton.joint_count() == 22);
        CHECK(c.skeleton.end_site_count() == 5);
        CHECK(c.skeleton.channel_count() == 132);
        CHECK(c.frames == 146);
        CHECK(c.skeleton.points[0].name == "joint_Root");
        CHECK(c.skeleton.points[find_pelvis(c)].name == "Hips");
        // Position channels replace OFFSET: Hips' local translation is its channel values, which
        // move along +Z, not its OFFSET.
        const int hips = *c.skeleton.find("Hips");
        CHECK(c.translations_at(c.frames - 1)[hips].z() - c.translations_at(0)[hips].z() > 300);
        CHECK(c.skeleton.find("Head_EndSite").has_value());
    }
    SECTION("CMU: mixed rotation orders in one file, CRLF, 120 fps without a leading zero") {
        const auto c = motion::load_bvh(test_data::file("cmu/131_01.bvh"));
        CHECK(c.skeleton.joint_count() == 31);
        CHECK(c.skeleton.end_site_count() == 7);
        CHECK(c.frames == 994);
        CHECK(c.frame_time == Approx(0.0083333));
        std::set<std::vector<motion::channel>> orders;
        for (const auto& p : c.skeleton.points)
            if (p.channels.size() == 3) orders.insert(p.channels);
        CHECK(orders.size() == 2);
    }
    SECTION("a one-frame file at 24 fps") {
        const auto c = motion::load_bvh(test_data::file("edge_cases/deep_motion_editing/rest.bvh"));
        CHECK(c.frames == 1);
        CHECK(c.fps() == Approx(24).epsilon(1e-4));
        CHECK(c.skeleton.joint_count() == 31);
    }
}

TEST_CASE("read, write, read gives the same clip for every shared file", "[bvh][data]") {
    for (const auto& path : test_data::all_bvh_files()) {
        INFO(path.string());
        const motion::clip original = motion::load_bvh(path);
        std::ostringstream written;
        motion::write_bvh(original, written);
        const motion::clip again = motion::parse_bvh(written.str(), "written");
        REQUIRE(again.skeleton.same_structure(original.skeleton));
        REQUIRE(again.frames == original.frames);
        CHECK(again.frame_time == original.frame_time);
        double scale = 1;
        for (const auto& t : original.translations) scale = std::max(scale, t.cwiseAbs().maxCoeff());
        double worst_rotation = 0;
        double worst_translation = 0;
        for (std::size_t n = 0; n < original.rotations.size(); ++n) {
            worst_rotation =
                std::max(worst_rotation, quaternion_distance(original.rotations[n], again.rotations[n]));
            worst_translation = std::max(
                worst_translation, (original.translations[n] - again.translations[n]).cwiseAbs().maxCoeff());
        }
        CHECK(worst_rotation < 1e-5);
        CHECK(worst_translation < 1e-5 * scale);
    }
}

TEST_CASE("joints with fewer than three rotation channels keep their angles through a write", "[bvh]") {
    const std::string text =
        "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 4 Xposition Yposition Zposition Yrotation\n"
        " JOINT A\n {\n  OFFSET 0 1 0\n  CHANNELS 2 Zrotation Xrotation\n  End Site\n  {\n   OFFSET 0 1 0\n  "
        "}\n }\n}\n"
        "MOTION\nFrames: 2\nFrame Time: 0.04\n1 2 3 -130 -20 170\n0 0 0 45 80 -95\n";
    const auto original = motion::parse_bvh(text, "partial");
    std::ostringstream written;
    motion::write_bvh(original, written);
    const auto again = motion::parse_bvh(written.str(), "written");
    for (std::size_t n = 0; n < original.rotations.size(); ++n)
        CHECK(quaternion_distance(original.rotations[n], again.rotations[n]) < 1e-7);
}

TEST_CASE("save_bvh writes a file that load_bvh reads back", "[bvh]") {
    const auto original = motion::load_bvh(test_data::file("edge_cases/perfume/A_test.bvh"));
    const auto path = std::filesystem::temp_directory_path() / "motion_save_bvh_test.bvh";
    motion::save_bvh(original, path);
    const auto again = motion::load_bvh(path);
    CHECK(again.frames == original.frames);
    CHECK(again.skeleton.same_structure(original.skeleton));
    std::filesystem::remove(path);
}
