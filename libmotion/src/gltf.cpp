#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <motion/files.hpp>
#include <motion/gltf.hpp>
#include <motion/input_error.hpp>
#include <motion/kinematics.hpp>
#include <motion/settings_error.hpp>
#include <ostream>

namespace motion {
namespace {

// glTF's enumerations (the specification's numbers; tinygltf names them as macros).
constexpr int array_buffer = TINYGLTF_TARGET_ARRAY_BUFFER;
constexpr int float_component = TINYGLTF_COMPONENT_TYPE_FLOAT;
constexpr int unsigned_short_component = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;

/// Appends arrays to the model's one buffer, each in a view of its own on a 4-byte boundary,
/// and describes them by accessors.
class buffer_writer {
  public:
    explicit buffer_writer(tinygltf::Model& model) : model_(model) { model_.buffers.resize(1); }

    /// An accessor over `values`, `width` components of each element (1 scalar, 3 vec3, 4 vec4,
    /// 16 mat4). `target` is the view's (0 for animation and skin data, which have none); with
    /// `bounds`, the accessor's min and max (required of positions and animation times).
    template <class T>
    int add(const std::vector<T>& values, int width, int component, int target, bool bounds = false) {
        auto& bytes = model_.buffers[0].data;
        bytes.resize((bytes.size() + 3) / 4 * 4, 0);
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = bytes.size();
        view.byteLength = values.size() * sizeof(T);
        view.target = target;
        bytes.resize(bytes.size() + view.byteLength);
        std::memcpy(bytes.data() + view.byteOffset, values.data(), view.byteLength);
        model_.bufferViews.push_back(view);

        tinygltf::Accessor accessor;
        accessor.bufferView = static_cast<int>(model_.bufferViews.size()) - 1;
        accessor.componentType = component;
        accessor.count = values.size() / width;
        accessor.type = width == 1   ? TINYGLTF_TYPE_SCALAR
                        : width == 3 ? TINYGLTF_TYPE_VEC3
                        : width == 4 ? TINYGLTF_TYPE_VEC4
                                     : TINYGLTF_TYPE_MAT4;
        if (bounds) {
            accessor.minValues.assign(width, std::numeric_limits<double>::infinity());
            accessor.maxValues.assign(width, -std::numeric_limits<double>::infinity());
            for (std::size_t k = 0; k < values.size(); ++k) {
                auto& low = accessor.minValues[k % width];
                auto& high = accessor.maxValues[k % width];
                low = std::min(low, static_cast<double>(values[k]));
                high = std::max(high, static_cast<double>(values[k]));
            }
        }
        model_.accessors.push_back(accessor);
        return static_cast<int>(model_.accessors.size()) - 1;
    }

  private:
    tinygltf::Model& model_;
};

/// Every point's position in the bind pose: the first frame's translations, no rotation, file
/// units. (Not the OFFSETs: where a joint's position channels differ from its OFFSET, a bone
/// modelled on the OFFSET would miss its child.)
std::vector<Eigen::Vector3d> bind_positions(const clip& c) {
    std::vector<Eigen::Vector3d> at(c.points());
    for (int i = 0; i < c.points(); ++i) {
        const int parent = c.skeleton.points[i].parent;
        at[i] = (parent < 0 ? Eigen::Vector3d::Zero() : at[parent]) + c.translations_at(0)[i];
    }
    return at;
}

/// The flat-shaded triangles of an octahedral bone from `head` to `tail` (Blender's shape):
/// a square ring a fifth of the way along, `width` times the length across.
struct bone_mesh {
    std::vector<float> positions, normals, weights;
    std::vector<std::uint16_t> joints;

    void add_bone(const Eigen::Vector3d& head, const Eigen::Vector3d& tail, double width, int joint) {
        const Eigen::Vector3d along = tail - head;
        const double length = along.norm();
        const Eigen::Vector3d axis = along / length;
        // Across the bone from the coordinate axis least along it: never parallel.
        Eigen::Index least = 0;
        axis.cwiseAbs().minCoeff(&least);
        const Eigen::Vector3d u =
            axis.cross(Eigen::Vector3d::Unit(least)).normalized() * (width * length / 2);
        const Eigen::Vector3d v = axis.cross(u);
        const Eigen::Vector3d centre = head + 0.2 * along;
        const std::array<Eigen::Vector3d, 4> ring{centre + u, centre + v, centre - u, centre - v};
        const Eigen::Vector3d middle = (head + tail + 4 * centre) / 6;
        for (int k = 0; k < 4; ++k) {
            for (const Eigen::Vector3d& apex : {head, tail}) {
                std::array<Eigen::Vector3d, 3> face{apex, ring[k], ring[(k + 1) % 4]};
                Eigen::Vector3d normal = (face[1] - face[0]).cross(face[2] - face[0]).normalized();
                // Counter-clockwise seen from outside, as glTF's front faces are.
                if (normal.dot((face[0] + face[1] + face[2]) / 3 - middle) < 0) {
                    std::swap(face[1], face[2]);
                    normal = -normal;
                }
                for (const auto& corner : face) {
                    positions.insert(positions.end(),
                                     {static_cast<float>(corner.x()), static_cast<float>(corner.y()),
                                      static_cast<float>(corner.z())});
                    normals.insert(normals.end(),
                                   {static_cast<float>(normal.x()), static_cast<float>(normal.y()),
                                    static_cast<float>(normal.z())});
                    joints.insert(joints.end(), {static_cast<std::uint16_t>(joint), 0, 0, 0});
                    weights.insert(weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
                }
            }
        }
    }
};

/// The points whose translation moves: position channels, and some frame away from the first by
/// more than a millionth of the skeleton's size (exporters write constant offsets as channels).
std::vector<bool> moving_translations(const clip& c) {
    const double tolerance = 1e-6 * auto_length_unit(c.skeleton, find_pelvis(c));
    std::vector<bool> moving(c.points(), false);
    for (int p = 0; p < c.points(); ++p) {
        const auto& channels = c.skeleton.points[p].channels;
        const bool has_position = std::any_of(channels.begin(), channels.end(), [](channel ch) {
            return ch == channel::x_position || ch == channel::y_position || ch == channel::z_position;
        });
        for (int f = 1; has_position && f < c.frames && !moving[p]; ++f)
            moving[p] = (c.translations_at(f)[p] - c.translations_at(0)[p]).cwiseAbs().maxCoeff() > tolerance;
    }
    return moving;
}

bool has_rotation(const skeleton_point& p) {
    return std::any_of(p.channels.begin(), p.channels.end(), [](channel ch) {
        return ch == channel::x_rotation || ch == channel::y_rotation || ch == channel::z_rotation;
    });
}

tinygltf::Model gltf_model(const clip& c, const gltf_options& options) {
    const double scale = options.metres_per_unit;
    const int points = c.points();
    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "motiongraph";
    buffer_writer buffer(model);

    // The points as nodes, posed as in the first frame.
    for (int p = 0; p < points; ++p) {
        tinygltf::Node node;
        node.name = c.skeleton.points[p].name;
        const Eigen::Vector3d t = c.translations_at(0)[p] * scale;
        const Eigen::Quaterniond q = c.rotations_at(0)[p].normalized();
        node.translation = {t.x(), t.y(), t.z()};
        node.rotation = {q.x(), q.y(), q.z(), q.w()};
        model.nodes.push_back(node);
    }
    tinygltf::Scene scene;
    scene.name = c.name;
    for (int p = 0; p < points; ++p) {
        const int parent = c.skeleton.points[p].parent;
        (parent < 0 ? scene.nodes : model.nodes[parent].children).push_back(p);
    }

    // The skin: every point a joint. The mesh is modelled in the bind pose.
    const std::vector<Eigen::Vector3d> rest = bind_positions(c);
    tinygltf::Skin skin;
    skin.name = c.name;
    skin.skeleton = scene.nodes.front();
    std::vector<float> inverse_binds;
    for (int p = 0; p < points; ++p) {
        skin.joints.push_back(p);
        const Eigen::Vector3d t = -rest[p] * scale;
        inverse_binds.insert(inverse_binds.end(),
                             {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, static_cast<float>(t.x()),
                              static_cast<float>(t.y()), static_cast<float>(t.z()), 1});
    }
    skin.inverseBindMatrices = buffer.add(inverse_binds, 16, float_component, 0);
    model.skins.push_back(skin);

    // The bones below the pelvis (above it, a bone would stay behind on the floor).
    const int pelvis = find_pelvis(c);
    bone_mesh bones;
    for (int p = 0; p < points; ++p) {
        const int parent = c.skeleton.points[p].parent;
        if (parent < 0 || !c.skeleton.is_at_or_below(parent, pelvis)) continue;
        if ((rest[p] - rest[parent]).norm() <= 0) continue;
        bones.add_bone(rest[parent] * scale, rest[p] * scale, options.bone_width, parent);
    }
    if (!bones.positions.empty()) {
        tinygltf::Material material;
        material.name = "bone";
        // Linear values: a mid grey-blue on screen (sRGB about 137, 149, 173).
        material.pbrMetallicRoughness.baseColorFactor = {0.25, 0.3, 0.42, 1};
        material.pbrMetallicRoughness.metallicFactor = 0;
        material.pbrMetallicRoughness.roughnessFactor = 0.7;
        model.materials.push_back(material);
        tinygltf::Primitive primitive;
        primitive.mode = TINYGLTF_MODE_TRIANGLES;
        primitive.material = 0;
        primitive.attributes["POSITION"] =
            buffer.add(bones.positions, 3, float_component, array_buffer, true);
        primitive.attributes["NORMAL"] = buffer.add(bones.normals, 3, float_component, array_buffer);
        primitive.attributes["JOINTS_0"] =
            buffer.add(bones.joints, 4, unsigned_short_component, array_buffer);
        primitive.attributes["WEIGHTS_0"] = buffer.add(bones.weights, 4, float_component, array_buffer);
        tinygltf::Mesh mesh;
        mesh.name = c.name + "_bones";
        mesh.primitives.push_back(primitive);
        model.meshes.push_back(mesh);
        tinygltf::Node node;
        node.name = mesh.name;
        node.mesh = 0;
        node.skin = 0;
        model.nodes.push_back(node);
        scene.nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
    }
    model.scenes.push_back(scene);
    model.defaultScene = 0;

    // The animation: a key per frame, shared by every channel.
    tinygltf::Animation animation;
    animation.name = c.name;
    std::vector<float> times(c.frames);
    for (int f = 0; f < c.frames; ++f) times[f] = static_cast<float>(f * c.frame_time);
    const int input = buffer.add(times, 1, float_component, 0, true);
    const auto add_channel = [&](int node, const char* path, int output) {
        tinygltf::AnimationSampler sampler;
        sampler.input = input;
        sampler.output = output;
        sampler.interpolation = "LINEAR";
        animation.samplers.push_back(sampler);
        tinygltf::AnimationChannel channel;
        channel.sampler = static_cast<int>(animation.samplers.size()) - 1;
        channel.target_node = node;
        channel.target_path = path;
        animation.channels.push_back(channel);
    };
    const std::vector<bool> moving = moving_translations(c);
    for (int p = 0; p < points; ++p) {
        if (moving[p]) {
            std::vector<float> values;
            values.reserve(3 * static_cast<std::size_t>(c.frames));
            for (int f = 0; f < c.frames; ++f) {
                const Eigen::Vector3d t = c.translations_at(f)[p] * scale;
                values.insert(values.end(), {static_cast<float>(t.x()), static_cast<float>(t.y()),
                                             static_cast<float>(t.z())});
            }
            add_channel(p, "translation", buffer.add(values, 3, float_component, 0));
        }
        if (has_rotation(c.skeleton.points[p])) {
            std::vector<float> values;
            values.reserve(4 * static_cast<std::size_t>(c.frames));
            Eigen::Quaterniond previous = Eigen::Quaterniond::Identity();
            for (int f = 0; f < c.frames; ++f) {
                Eigen::Quaterniond q = c.rotations_at(f)[p].normalized();
                // q and -q are one rotation: the one nearer the last key, so no key turns the long way.
                if (f > 0 && q.dot(previous) < 0) q.coeffs() = -q.coeffs();
                previous = q;
                values.insert(values.end(), {static_cast<float>(q.x()), static_cast<float>(q.y()),
                                             static_cast<float>(q.z()), static_cast<float>(q.w())});
            }
            add_channel(p, "rotation", buffer.add(values, 4, float_component, 0));
        }
    }
    if (!animation.channels.empty()) model.animations.push_back(animation);
    return model;
}

}  // namespace

void gltf_options::validate() const {
    if (!(std::isfinite(metres_per_unit) && metres_per_unit > 0 && metres_per_unit <= 1e6))
        throw settings_error("metres_per_unit", "must be in (0, 1e6]");
    if (!(std::isfinite(bone_width) && bone_width > 0 && bone_width <= 1))
        throw settings_error("bone_width", "must be in (0, 1]");
}

std::optional<gltf_container> gltf_container_of(const std::filesystem::path& path) {
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (extension == ".glb") return gltf_container::binary;
    if (extension == ".gltf") return gltf_container::text;
    return std::nullopt;
}

void write_gltf(const clip& c, std::ostream& out, const gltf_options& options) {
    options.validate();
    if (c.frames < 1) throw input_error(c.source, "has no frames to export");
    // JOINTS_0 holds unsigned shorts.
    if (c.points() > 65535)
        throw input_error(c.source,
                          "has " + std::to_string(c.points()) + " points; glTF export takes at most 65535");
    const tinygltf::Model model = gltf_model(c, options);
    tinygltf::TinyGLTF writer;
    const bool binary = options.container == gltf_container::binary;
    if (!writer.WriteGltfSceneToStream(&model, out, !binary, binary))
        throw input_error(c.source, "could not be written as glTF");
}

void save_gltf(const clip& c, const std::filesystem::path& path, gltf_options options) {
    const auto container = gltf_container_of(path);
    if (!container) throw input_error(path.string(), "is not a glTF file name: expected .glb or .gltf");
    options.container = *container;
    write_file_atomically(path, [&](std::ostream& out) { write_gltf(c, out, options); });
}

}  // namespace motion
