// glTF export read back by tinygltf's loader: the skeleton, the skin, the animation's keys and the
// poses they give against forward kinematics. (tests/browser/gltf_test.mjs checks the files with
// the Khronos validator and three.js.)

#include <tiny_gltf.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <motion/bvh.hpp>
#include <motion/gltf.hpp>
#include <motion/input_error.hpp>
#include <motion/kinematics.hpp>
#include <motion/settings_error.hpp>
#include <sstream>

#include "test_data.hpp"

namespace {

tinygltf::Model read_back(const std::string& bytes, motion::gltf_container container) {
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string error, warning;
    const bool ok = container == motion::gltf_container::binary
                        ? loader.LoadBinaryFromMemory(&model, &error, &warning,
                                                      reinterpret_cast<const unsigned char*>(bytes.data()),
                                                      static_cast<unsigned>(bytes.size()))
                        : loader.LoadASCIIFromString(&model, &error, &warning, bytes.data(),
                                                     static_cast<unsigned>(bytes.size()), "");
    INFO(error << warning);
    REQUIRE(ok);
    CHECK(warning.empty());
    return model;
}

std::string exported(const motion::clip& c, const motion::gltf_options& options = {}) {
    std::ostringstream out;
    motion::write_gltf(c, out, options);
    return out.str();
}

/// Accessor `index`'s floats.
std::vector<float> floats(const tinygltf::Model& model, int index) {
    const auto& accessor = model.accessors.at(index);
    REQUIRE(accessor.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
    const auto& view = model.bufferViews.at(accessor.bufferView);
    const std::size_t count = accessor.count * tinygltf::GetNumComponentsInType(accessor.type);
    std::vector<float> values(count);
    std::memcpy(values.data(),
                model.buffers.at(view.buffer).data.data() + view.byteOffset + accessor.byteOffset,
                count * sizeof(float));
    return values;
}

/// The world positions of the clip's points at every frame, from the glTF's nodes and keys
/// alone (lengths in metres).
std::vector<Eigen::Vector3d> gltf_positions(const tinygltf::Model& model, int points, int frames) {
    std::vector<Eigen::Vector3d> translation(points);
    std::vector<Eigen::Quaterniond> rotation(points);
    std::vector<int> parent(points, -1);
    for (int p = 0; p < points; ++p) {
        const auto& node = model.nodes[p];
        translation[p] = {node.translation[0], node.translation[1], node.translation[2]};
        rotation[p] =
            Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
        for (int child : node.children) parent[child] = p;
    }
    struct keys {
        int node;
        bool rotation;
        std::vector<float> values;
    };
    std::vector<keys> channels;
    for (const auto& channel : model.animations.at(0).channels)
        channels.push_back({channel.target_node, channel.target_path == "rotation",
                            floats(model, model.animations[0].samplers[channel.sampler].output)});
    std::vector<Eigen::Vector3d> positions;
    std::vector<Eigen::Quaterniond> world_rotation(points);
    for (int f = 0; f < frames; ++f) {
        for (const auto& k : channels) {
            const float* v = k.values.data() + static_cast<std::size_t>(f) * (k.rotation ? 4 : 3);
            if (k.rotation)
                rotation[k.node] = Eigen::Quaterniond(v[3], v[0], v[1], v[2]);
            else
                translation[k.node] = Eigen::Vector3d(v[0], v[1], v[2]);
        }
        const std::size_t first = positions.size();
        for (int p = 0; p < points; ++p) {
            if (parent[p] < 0) {
                positions.push_back(translation[p]);
                world_rotation[p] = rotation[p];
            } else {
                positions.push_back(positions[first + parent[p]] +
                                    world_rotation[parent[p]] * translation[p]);
                world_rotation[p] = world_rotation[parent[p]] * rotation[p];
            }
        }
    }
    return positions;
}

}  // namespace

TEST_CASE(
    "a glTF export holds the skeleton, a skin bound in the first frame's translations and the animation",
    "[gltf][data]") {
    for (const char* name : {"locomotion/bandai_namco_2_normal/dataset-2_run_normal_001.bvh",
                             "cmu/131_02.bvh", "edge_cases/deep_motion_editing/rest.bvh"}) {
        INFO(name);
        const motion::clip c = motion::load_bvh(test_data::file(name));
        const double metres = 0.02;
        motion::gltf_options options;
        options.metres_per_unit = metres;
        const tinygltf::Model model = read_back(exported(c, options), motion::gltf_container::binary);
        const int points = c.points();

        // Nodes: the points by name and parent, then the mesh's.
        REQUIRE(static_cast<int>(model.nodes.size()) == points + 1);
        for (int p = 0; p < points; ++p) {
            CHECK(model.nodes[p].name == c.skeleton.points[p].name);
            // Posed as in the first frame, for viewers that do not play the animation.
            const Eigen::Vector3d t = c.translations_at(0)[p] * metres;
            const Eigen::Quaterniond q = c.rotations_at(0)[p].normalized();
            CHECK(model.nodes[p].translation == std::vector<double>{t.x(), t.y(), t.z()});
            CHECK(model.nodes[p].rotation == std::vector<double>{q.x(), q.y(), q.z(), q.w()});
            for (int child : model.nodes[p].children) CHECK(c.skeleton.points[child].parent == p);
        }
        CHECK(model.nodes[points].mesh == 0);
        CHECK(model.nodes[points].skin == 0);
        REQUIRE(model.scenes.size() == 1);
        CHECK(model.scenes[0].nodes == std::vector<int>{0, points});

        // The skin: every point, each inverse bind matrix taking its bind position (the first
        // frame's translations, no rotation) to the origin.
        REQUIRE(model.skins.size() == 1);
        CHECK(static_cast<int>(model.skins[0].joints.size()) == points);
        const std::vector<float> binds = floats(model, model.skins[0].inverseBindMatrices);
        for (int p = 0; p < points; ++p) {
            Eigen::Vector3d rest = Eigen::Vector3d::Zero();
            for (int q = p; q >= 0; q = c.skeleton.points[q].parent) rest += c.translations_at(0)[q];
            const Eigen::Map<const Eigen::Matrix4f> bind(binds.data() + 16 * p);
            const Eigen::Vector4f moved = bind * Eigen::Vector4f(static_cast<float>(rest.x() * metres),
                                                                 static_cast<float>(rest.y() * metres),
                                                                 static_cast<float>(rest.z() * metres), 1);
            CHECK(moved.head<3>().norm() < 1e-5f);
            CHECK(bind.topLeftCorner<3, 3>().isIdentity());
        }

        // The animation: a key per frame; a rotation channel per joint that rotates, translations
        // only where they move.
        REQUIRE(model.animations.size() == 1);
        const auto& animation = model.animations[0];
        const std::vector<float> times = floats(model, animation.samplers.at(0).input);
        REQUIRE(static_cast<int>(times.size()) == c.frames);
        for (int f = 0; f < c.frames; ++f) CHECK(times[f] == static_cast<float>(f * c.frame_time));
        int rotation_channels = 0, translated_points = 0;
        for (const auto& channel : animation.channels) {
            if (channel.target_path == "rotation") ++rotation_channels;
            if (channel.target_path == "translation") {
                ++translated_points;
                CHECK(channel.target_node == motion::find_pelvis(c));
            }
        }
        CHECK(rotation_channels == c.skeleton.joint_count());
        CHECK(translated_points == (c.frames > 1 ? 1 : 0));

        // The pose at every frame, composed from the nodes and keys, is forward kinematics'.
        const motion::world_motion fk = motion::forward_kinematics(c);
        const std::vector<Eigen::Vector3d> posed = gltf_positions(model, points, c.frames);
        const double tolerance = 1e-5 * motion::auto_length_unit(c.skeleton, motion::find_pelvis(c));
        double worst = 0;
        for (std::size_t k = 0; k < posed.size(); ++k)
            worst = std::max(worst, (posed[k] / metres - fk.positions[k]).norm());
        CHECK(worst < tolerance);
    }
}

TEST_CASE("glTF export is deterministic, and .gltf embeds the buffer", "[gltf][data]") {
    const motion::clip c = motion::load_bvh(test_data::file("cmu/01_01.bvh"));
    CHECK(exported(c) == exported(c));
    motion::gltf_options text;
    text.container = motion::gltf_container::text;
    const std::string json = exported(c, text);
    CHECK(json.find("\"uri\": \"data:application/octet-stream;base64,") != std::string::npos);
    const tinygltf::Model from_text = read_back(json, motion::gltf_container::text);
    const tinygltf::Model from_binary = read_back(exported(c), motion::gltf_container::binary);
    CHECK(from_text.buffers.at(0).data == from_binary.buffers.at(0).data);
    CHECK(motion::gltf_container_of("walk.GLB") == motion::gltf_container::binary);
    CHECK(motion::gltf_container_of("dir.glb/walk.gltf") == motion::gltf_container::text);
    CHECK(!motion::gltf_container_of("walk.bvh"));
}

TEST_CASE("glTF export refuses bad options, names and clips", "[gltf]") {
    const motion::clip c = motion::load_bvh(test_data::file("cmu/01_01.bvh"));
    std::ostringstream out;
    motion::gltf_options options;
    options.metres_per_unit = 0;
    CHECK_THROWS_MATCHES(motion::write_gltf(c, out, options), motion::settings_error,
                         Catch::Matchers::Message("metres_per_unit: must be in (0, 1e6]"));
    options = {};
    options.bone_width = 1.5;
    CHECK_THROWS_MATCHES(motion::write_gltf(c, out, options), motion::settings_error,
                         Catch::Matchers::Message("bone_width: must be in (0, 1]"));
    const auto folder = std::filesystem::temp_directory_path() / "motion_gltf_test";
    std::filesystem::create_directories(folder);
    CHECK_THROWS_AS(motion::save_gltf(c, folder / "walk.bvh"), motion::input_error);
    CHECK(!std::filesystem::exists(folder / "walk.bvh"));
    motion::clip empty = c;
    empty.frames = 0;
    empty.rotations.clear();
    empty.translations.clear();
    CHECK_THROWS_AS(motion::save_gltf(empty, folder / "empty.glb"), motion::input_error);
    CHECK(!std::filesystem::exists(folder / "empty.glb"));
    motion::save_gltf(c, folder / "walk.glb");
    CHECK(std::filesystem::file_size(folder / "walk.glb") > 0);
    std::filesystem::remove_all(folder);
}
