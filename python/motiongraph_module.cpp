// `import motiongraph`: the library in Python's terms (docs/python.md). Arrays cross as numpy
// arrays; scoring, building, synthesis and fitting release the GIL while they run.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <cstring>
#include <motion/bvh.hpp>
#include <motion/clip_distance.hpp>
#include <motion/features.hpp>
#include <motion/fitting.hpp>
#include <motion/graph_builder.hpp>
#include <motion/graph_io.hpp>
#include <motion/input_error.hpp>
#include <motion/kinematics.hpp>
#include <motion/metric.hpp>
#include <motion/perceptual.hpp>
#include <motion/period.hpp>
#include <motion/resample.hpp>
#include <motion/scoring.hpp>
#include <motion/settings_error.hpp>
#include <motion/synthesis.hpp>
#include <motion/transitions.hpp>
#include <sstream>

namespace py = pybind11;
using namespace py::literals;

namespace {

using doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// frames x points x width doubles, from `get(frame, point, out)`.
template <class Get>
doubles per_point(int frames, int points, int width, Get&& get) {
    doubles a({frames, points, width});
    double* out = a.mutable_data();
    for (int f = 0; f < frames; ++f)
        for (int p = 0; p < points; ++p, out += width) get(f, p, out);
    return a;
}

void require_shape(const doubles& a, int frames, int points, int width, const char* name) {
    if (a.ndim() != 3 || a.shape(0) != frames || a.shape(1) != points || a.shape(2) != width)
        throw py::value_error(std::string(name) + " must be frames x points x " + std::to_string(width) +
                              " (" + std::to_string(frames) + " x " + std::to_string(points) + " x " +
                              std::to_string(width) + ")");
}

/// "name[frame, point]" for the k-th value of a frames x points array.
std::string element(const char* name, std::size_t k, int points) {
    return std::string(name) + "[" + std::to_string(k / points) + ", " + std::to_string(k % points) + "]";
}

doubles rotations_array(const std::vector<Eigen::Quaterniond>& q, int frames, int points) {
    return per_point(frames, points, 4, [&](int f, int p, double* out) {
        const auto& r = q[static_cast<std::size_t>(f) * points + p];
        out[0] = r.x(), out[1] = r.y(), out[2] = r.z(), out[3] = r.w();
    });
}

doubles vectors_array(const std::vector<Eigen::Vector3d>& v, int frames, int points) {
    return per_point(frames, points, 3, [&](int f, int p, double* out) {
        const auto& x = v[static_cast<std::size_t>(f) * points + p];
        out[0] = x.x(), out[1] = x.y(), out[2] = x.z();
    });
}

/// Forward kinematics, velocities beside it.
struct world_pose {
    motion::world_motion motion;
    std::vector<Eigen::Vector3d> velocities;
};

/// Keyword arguments onto a settings object's attributes: an unknown one is a TypeError, so that
/// a misspelt setting is not silently ignored.
void apply_settings(py::object settings, const py::kwargs& kwargs, const char* function) {
    for (const auto& [key, value] : kwargs) {
        const std::string name = py::str(key);
        if (!py::hasattr(settings, name.c_str()))
            throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" + name +
                                 "'");
        try {
            settings.attr(name.c_str()) = value;
        } catch (py::error_already_set& e) {
            // pybind11's own words list the setter's C++ signature, not the argument.
            if (!e.matches(PyExc_TypeError)) throw;
            const py::object now = settings.attr(name.c_str());
            const std::string expected =
                now.is_none() ? "a number or None" : std::string(py::str(now.get_type().attr("__name__")));
            const std::string given = py::str(value.get_type().attr("__name__"));
            throw py::type_error(std::string(function) + "(): " + name + " must be " + expected + ", not " +
                                 given);
        }
    }
}

/// "<Type field=value, ...>" over the type's properties, in the order they were bound.
std::string properties_repr(const py::object& self) {
    const py::object type = py::type::of(self);
    std::string fields;
    for (const auto& [key, value] : py::dict(type.attr("__dict__"))) {
        if (!py::isinstance(value, py::module_::import("builtins").attr("property"))) continue;
        const std::string name = py::str(key);
        fields += (fields.empty() ? "" : ", ") + name + "=" + std::string(py::repr(self.attr(name.c_str())));
    }
    return "<" + std::string(py::str(type.attr("__name__"))) + " " + fields + ">";
}

motion::metric metric_or_default(const std::optional<motion::metric>& m) {
    return m ? *m : motion::default_metric();
}

std::vector<motion::frame_features> features_of(const std::vector<motion::clip>& clips,
                                                const motion::metric& m) {
    std::vector<motion::frame_features> features;
    features.reserve(clips.size());
    for (const auto& c : clips) features.push_back(motion::make_features(c, m));
    return features;
}

/// A graph with what it was built from, as build_graph returns it and load_graph reads it.
struct graph_handle {
    motion::graph_file file;
    std::vector<motion::transition_candidate> candidates;  ///< of a build: under their thresholds
};

}  // namespace

PYBIND11_MODULE(motiongraph, m) {
    m.doc() = "Motion graphs from motion-capture clips, scored by a perceptual metric (docs/python.md).";

    // Errors: an input's problem names its file, line and column; a setting's, its field.
    static py::exception<motion::input_error> input_error(m, "InputError", PyExc_ValueError);
    static py::exception<motion::settings_error> settings_error(m, "SettingsError", PyExc_ValueError);
    input_error.doc() =
        "A problem with an input file or value: .file, .line and .column (0: not known), .message.";
    settings_error.doc() = "A setting out of its range: .field and .message.";
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const motion::input_error& e) {
            py::object error = py::handle(input_error.ptr())(e.what());
            error.attr("file") = e.file();
            error.attr("line") = e.line();
            error.attr("column") = e.column();
            error.attr("message") = e.message();
            PyErr_SetObject(input_error.ptr(), error.ptr());
        } catch (const motion::settings_error& e) {
            py::object error = py::handle(settings_error.ptr())(e.what());
            error.attr("field") = e.field();
            error.attr("message") = e.message();
            PyErr_SetObject(settings_error.ptr(), error.ptr());
        } catch (const motion::build_error& e) {
            PyErr_SetString(PyExc_RuntimeError, e.what());
        }
    });

    // Clips.
    py::class_<motion::clip>(m, "Clip",
                             "A motion clip: a skeleton and every point's local rotation and translation.")
        .def_readwrite("name", &motion::clip::name)
        .def_readonly("source", &motion::clip::source, "the file it was read from")
        .def_readonly("frame_time", &motion::clip::frame_time, "seconds between frames")
        .def_readonly("frames", &motion::clip::frames)
        .def_property_readonly("fps", &motion::clip::fps)
        .def_property_readonly("duration", &motion::clip::duration, "frames x frame_time, seconds")
        .def_property_readonly(
            "joints",
            [](const motion::clip& c) {
                std::vector<std::string> names;
                for (const auto& p : c.skeleton.points) names.push_back(p.name);
                return names;
            },
            "every point's name, joints and end sites (<parent>_EndSite), in file order")
        .def_property_readonly(
            "parents",
            [](const motion::clip& c) {
                std::vector<int> parents;
                for (const auto& p : c.skeleton.points) parents.push_back(p.parent);
                return parents;
            },
            "each point's parent index, -1 for the root; parents come first")
        .def_property_readonly(
            "offsets",
            [](const motion::clip& c) {
                doubles a({c.points(), 3});
                for (int p = 0; p < c.points(); ++p)
                    std::memcpy(a.mutable_data(p, 0), c.skeleton.points[p].offset.data(), 3 * sizeof(double));
                return a;
            },
            "points x 3: each point's rest offset from its parent, file units")
        .def_property(
            "rotations",
            [](const motion::clip& c) { return rotations_array(c.rotations, c.frames, c.points()); },
            [](motion::clip& c, const doubles& a) {
                require_shape(a, c.frames, c.points(), 4, "rotations");
                // Checked whole before the clip changes: save_bvh could not write a NaN, nor
                // normalize a zero quaternion into a rotation.
                std::vector<Eigen::Quaterniond> rotations(c.rotations.size());
                const double* in = a.data();
                for (std::size_t k = 0; k < rotations.size(); ++k, in += 4) {
                    const Eigen::Quaterniond q(in[3], in[0], in[1], in[2]);
                    const double norm = q.norm();
                    if (!(std::isfinite(norm) && norm > 0))
                        throw py::value_error(element("rotations", k, c.points()) +
                                              " must be a quaternion of finite numbers, not all 0");
                    rotations[k] = q.normalized();
                }
                c.rotations = std::move(rotations);
            },
            "frames x points x 4: local rotations as unit quaternions (x, y, z, w); a copy, set it whole")
        .def_property(
            "translations",
            [](const motion::clip& c) { return vectors_array(c.translations, c.frames, c.points()); },
            [](motion::clip& c, const doubles& a) {
                require_shape(a, c.frames, c.points(), 3, "translations");
                std::vector<Eigen::Vector3d> translations(c.translations.size());
                const double* in = a.data();
                for (std::size_t k = 0; k < translations.size(); ++k, in += 3) {
                    translations[k] = Eigen::Vector3d(in[0], in[1], in[2]);
                    if (!translations[k].allFinite())
                        throw py::value_error(element("translations", k, c.points()) + " must be finite");
                }
                c.translations = std::move(translations);
            },
            "frames x points x 3: local translations from the parent, file units; a copy, set it whole")
        .def("__repr__", [](const motion::clip& c) {
            return "<Clip '" + c.name + "': " + std::to_string(c.frames) + " frames at " +
                   std::string(py::str("{:.6g}").format(c.fps())) + " fps, " + std::to_string(c.points()) +
                   " points>";
        });
    m.def("load_bvh", &motion::load_bvh, "path"_a, "Reads a BVH file; the clip's name is the file's stem.");
    m.def(
        "load_bvh_files",
        [](const std::vector<std::filesystem::path>& paths, int threads) {
            const py::gil_scoped_release unlocked;
            return motion::load_bvh_files(paths, threads);
        },
        "paths"_a, "threads"_a = 0,
        "Reads BVH files on `threads` threads (0: all cores), in order; when some are bad, raises the "
        "first bad file's error in that order.");
    m.def("parse_bvh", &motion::parse_bvh, "text"_a, "name"_a,
          "Parses BVH text; `name` labels the clip and errors.");
    m.def("save_bvh", &motion::save_bvh, "clip"_a, "path"_a,
          "Writes a clip as BVH (through a temporary file).");

    py::class_<world_pose>(m, "WorldMotion",
                           "World positions, rotations and velocities of every point, every frame.")
        .def_property_readonly(
            "positions",
            [](const world_pose& w) {
                return vectors_array(w.motion.positions, w.motion.frames, w.motion.points);
            },
            "frames x points x 3, file units")
        .def_property_readonly(
            "rotations",
            [](const world_pose& w) {
                return rotations_array(w.motion.rotations, w.motion.frames, w.motion.points);
            },
            "frames x points x 4, world rotations (x, y, z, w)")
        .def_property_readonly(
            "velocities",
            [](const world_pose& w) { return vectors_array(w.velocities, w.motion.frames, w.motion.points); },
            "frames x points x 3, file units per second (central differences)")
        .def_property_readonly("frame_time", [](const world_pose& w) { return w.motion.frame_time; });
    m.def(
        "forward_kinematics",
        [](const motion::clip& c) {
            world_pose w{motion::forward_kinematics(c), {}};
            w.velocities = motion::velocities(w.motion);
            return w;
        },
        "clip"_a, "World positions, rotations and velocities of every point.");
    m.def("find_pelvis", &motion::find_pelvis, "clip"_a,
          "The index of the joint that carries the trajectory.");

    // The metric.
    py::class_<motion::metric>(m, "Metric",
                               "The perceptual metric: per-joint weights, the measure F, the window.")
        .def_static("load", &motion::load_metric, "path"_a, "Reads a metric.json (docs/metric.md).")
        .def_static("parse", &motion::parse_metric, "text"_a, "source"_a = "metric",
                    "Parses metric.json text.")
        .def_static("default", &motion::default_metric, "The built-in metric.")
        .def("to_json", &motion::metric_to_json, "indent"_a = 2, "The metric as metric.json text.")
        .def("__repr__",
             [](const motion::metric& x) { return "<Metric " + motion::metric_to_json(x, -1) + ">"; });

    m.def(
        "score_matrix",
        [](const motion::clip& a, const std::optional<motion::clip>& b,
           const std::optional<motion::metric>& metric, int threads) {
            // All the work without the GIL, into a buffer the array then owns: no copy.
            auto scores = std::make_unique<std::vector<float>>();
            int rows = 0, cols = 0;
            {
                py::gil_scoped_release unlocked;
                const motion::metric chosen = metric_or_default(metric);
                const motion::frame_features fa = motion::make_features(a, chosen);
                const motion::frame_features fb = b ? motion::make_features(*b, chosen) : fa;
                rows = fa.frames, cols = fb.frames;
                scores->resize(static_cast<std::size_t>(rows) * cols);
                float* out = scores->data();
                motion::score_tiles(fa, fb, {.threads = threads}, [&](const motion::score_tile& t) {
                    for (int i = t.row_begin; i < t.row_end; ++i)
                        std::memcpy(out + static_cast<std::ptrdiff_t>(i) * cols + t.col_begin,
                                    t.scores.data() + static_cast<std::ptrdiff_t>(i - t.row_begin) * t.cols(),
                                    t.cols() * sizeof(float));
                });
            }
            float* data = scores->data();
            py::capsule owner(scores.release(), [](void* p) { delete static_cast<std::vector<float>*>(p); });
            return py::array_t<float>({rows, cols}, data, owner);
        },
        "a"_a, "b"_a = py::none(), "metric"_a = py::none(), "threads"_a = 0,
        "Every frame of a (rows) against every frame of b (columns; default a) at the metric's rate, as a "
        "float32 array; the same numbers as `graphbuild matrix`. Releases the GIL while it scores.");

    // Periods and whole-clip comparison.
    py::class_<motion::gait_period>(m, "Period", "One period (gait cycle) of a cyclic motion.")
        .def_readonly("start_frame", &motion::gait_period::start_frame)
        .def_readonly("period_frames", &motion::gait_period::period_frames)
        .def_readonly("period_seconds", &motion::gait_period::period_seconds)
        .def_readonly("clarity", &motion::gait_period::clarity)
        .def("__repr__", [](const motion::gait_period& p) {
            return "<Period " + std::to_string(p.period_frames) + " frames from " +
                   std::to_string(p.start_frame) + ">";
        });
    m.def(
        "find_period",
        [](const motion::clip& c, const std::optional<motion::metric>& metric) {
            py::gil_scoped_release unlocked;
            return motion::find_period(motion::make_features(c, metric_or_default(metric)));
        },
        "clip"_a, "metric"_a = py::none(), "One gait cycle: frames at the metric's rate.");
    m.def(
        "compare_clips",
        [](const motion::clip& a, const motion::clip& b, const std::optional<motion::metric>& metric,
           int slope_limit) {
            motion::clip_comparison r;
            {
                py::gil_scoped_release unlocked;
                const motion::metric chosen = metric_or_default(metric);
                r = motion::compare_clips(motion::make_features(a, chosen), motion::make_features(b, chosen),
                                          slope_limit);
            }
            py::array_t<int> curve({static_cast<py::ssize_t>(r.curve.size()), py::ssize_t{2}});
            for (std::size_t k = 0; k < r.curve.size(); ++k) {
                *curve.mutable_data(k, 0) = r.curve[k].first;
                *curve.mutable_data(k, 1) = r.curve[k].second;
            }
            py::array_t<float> grid({r.grid.rows(), r.grid.cols()});
            for (Eigen::Index i = 0; i < r.grid.rows(); ++i)
                for (Eigen::Index j = 0; j < r.grid.cols(); ++j) *grid.mutable_data(i, j) = r.grid(i, j);
            return py::dict("distance"_a = r.distance, "curve"_a = curve, "grid"_a = grid,
                            "period_a"_a = r.period_a, "period_b"_a = r.period_b);
        },
        "a"_a, "b"_a, "metric"_a = py::none(), "slope_limit"_a = 2,
        "Two cyclic motions as wholes: {distance, curve (N x 2 frames of a and b), grid, period_a, "
        "period_b}.");
    m.def(
        "clip_distances",
        [](const std::vector<motion::clip>& clips, const std::optional<motion::metric>& metric, int threads) {
            Eigen::MatrixXd table;
            {
                py::gil_scoped_release unlocked;
                table = motion::clip_distance_table(features_of(clips, metric_or_default(metric)), threads);
            }
            doubles out({table.rows(), table.cols()});
            for (Eigen::Index i = 0; i < table.rows(); ++i)
                for (Eigen::Index j = 0; j < table.cols(); ++j) *out.mutable_data(i, j) = table(i, j);
            return out;
        },
        "clips"_a, "metric"_a = py::none(), "threads"_a = 0,
        "The table of clip distances between cyclic motions (0 on the diagonal), as `graphbuild distances`.");

    // Transitions, graphs and walks.
    py::class_<motion::transition_candidate>(m, "TransitionCandidate",
                                             "A frame pair where a transition can go.")
        .def_readonly("from_clip", &motion::transition_candidate::from_clip)
        .def_readonly("from_frame", &motion::transition_candidate::from_frame)
        .def_readonly("to_clip", &motion::transition_candidate::to_clip)
        .def_readonly("to_frame", &motion::transition_candidate::to_frame)
        .def_readonly("score", &motion::transition_candidate::score)
        .def("__repr__", [](const motion::transition_candidate& c) {
            return "<TransitionCandidate " + std::to_string(c.from_clip) + ":" +
                   std::to_string(c.from_frame) + " -> " + std::to_string(c.to_clip) + ":" +
                   std::to_string(c.to_frame) + ">";
        });

    m.def(
        "find_transitions",
        [](const std::vector<motion::clip>& clips, const std::optional<motion::metric>& metric,
           const std::string& rule, double relative_threshold, double percentile, double threshold,
           int radius, int blend_half, int threads) {
            motion::transition_search_options options;
            if (rule == "relative")
                options.rule = motion::threshold_rule::relative;
            else if (rule == "percentile")
                options.rule = motion::threshold_rule::percentile;
            else if (rule == "absolute")
                options.rule = motion::threshold_rule::absolute;
            else
                throw motion::settings_error("rule",
                                             "must be relative, percentile or absolute, not '" + rule + "'");
            options.relative_threshold = relative_threshold;
            options.percentile = percentile;
            options.threshold = threshold;
            options.radius = radius;
            options.blend_half = blend_half;
            options.threads = threads;
            const motion::metric chosen = metric_or_default(metric);
            py::gil_scoped_release unlocked;
            return motion::find_transition_candidates(features_of(clips, chosen), options).candidates;
        },
        "clips"_a, "metric"_a = py::none(), "rule"_a = "relative", "relative_threshold"_a = 1.0,
        "percentile"_a = 1.0, "threshold"_a = 0.0, "radius"_a = 1, "blend_half"_a = 4, "threads"_a = 0,
        "Transition candidates between every pair of clips (each with itself too): local minima of the "
        "scores "
        "under each pair's threshold whose blends fit, by clips, then frames.");

    py::class_<motion::graph_build_settings>(m, "GraphBuildSettings",
                                             "How build_graph works (docs/graph.md has every field).")
        .def(py::init<>())
        .def_property(
            "rule",
            [](const motion::graph_build_settings& s) {
                return s.rule == motion::threshold_rule::relative     ? "relative"
                       : s.rule == motion::threshold_rule::percentile ? "percentile"
                                                                      : "absolute";
            },
            [](motion::graph_build_settings& s, const std::string& rule) {
                if (rule == "relative")
                    s.rule = motion::threshold_rule::relative;
                else if (rule == "percentile")
                    s.rule = motion::threshold_rule::percentile;
                else if (rule == "absolute")
                    s.rule = motion::threshold_rule::absolute;
                else
                    throw motion::settings_error(
                        "rule", "must be relative, percentile or absolute, not '" + rule + "'");
            },
            "the threshold rule: relative, percentile or absolute")
        .def_readwrite("relative_threshold", &motion::graph_build_settings::relative_threshold)
        .def_readwrite("percentile", &motion::graph_build_settings::percentile)
        .def_readwrite("threshold", &motion::graph_build_settings::threshold)
        .def_readwrite("radius", &motion::graph_build_settings::radius)
        .def_readwrite("blend_seconds", &motion::graph_build_settings::blend_seconds)
        .def_readwrite("slope_limit", &motion::graph_build_settings::slope_limit)
        .def_readwrite("cap_per_pair", &motion::graph_build_settings::cap_per_pair)
        .def_readwrite("node_spacing_seconds", &motion::graph_build_settings::node_spacing_seconds)
        .def_readwrite("bridges", &motion::graph_build_settings::bridges)
        .def_readwrite("bridge_blend_seconds", &motion::graph_build_settings::bridge_blend_seconds)
        .def_readwrite("bridge_limit", &motion::graph_build_settings::bridge_limit)
        .def_readwrite("bridges_per_island", &motion::graph_build_settings::bridges_per_island)
        .def_readwrite("island_seconds", &motion::graph_build_settings::island_seconds)
        .def_readwrite("min_coverage", &motion::graph_build_settings::min_coverage)
        .def_readwrite("threads", &motion::graph_build_settings::threads)
        .def("__repr__", &properties_repr)
        .def("validate", &motion::graph_build_settings::validate,
             "Raises SettingsError naming a field out of range.");

    py::class_<graph_handle>(m, "Graph", "A motion graph with the settings and report of its build.")
        .def_property_readonly("clips",
                               [](const graph_handle& g) {
                                   std::vector<std::string> names;
                                   for (const auto& c : g.file.graph.clips) names.push_back(c.name);
                                   return names;
                               })
        .def_property_readonly(
            "nodes",
            [](const graph_handle& g) {
                py::list nodes;
                for (const auto& n : g.file.graph.nodes) nodes.append(py::make_tuple(n.clip, n.frame));
                return nodes;
            },
            "(clip, frame) per node, by clip, then frame")
        .def_property_readonly(
            "edges",
            [](const graph_handle& g) {
                py::list edges;
                for (const auto& e : g.file.graph.edges)
                    edges.append(
                        py::dict("from"_a = e.from, "to"_a = e.to,
                                 "kind"_a = e.kind == motion::edge_kind::clip ? "clip" : "transition",
                                 "cost"_a = e.cost, "transition"_a = e.transition));
                return edges;
            })
        .def_property_readonly(
            "transitions",
            [](const graph_handle& g) {
                py::list transitions;
                for (const auto& t : g.file.graph.transitions)
                    transitions.append(py::dict(
                        "from_clip"_a = t.candidate.from_clip, "from_frame"_a = t.candidate.from_frame,
                        "to_clip"_a = t.candidate.to_clip, "to_frame"_a = t.candidate.to_frame,
                        "score"_a = t.candidate.score, "cost"_a = t.curve_cost,
                        "blend_frames"_a = t.blend_frames, "bridge"_a = t.bridge, "curve"_a = t.curve));
                return transitions;
            })
        .def_property_readonly(
            "candidates", [](const graph_handle& g) { return g.candidates; },
            "of a build: every candidate under its pair's threshold, before spacing")
        .def_property_readonly("settings", [](const graph_handle& g) { return g.file.settings; })
        .def_property_readonly(
            "coverage_percent",
            [](const graph_handle& g) {
                return std::min(g.file.report.clip_coverage_percent(),
                                g.file.report.frame_coverage_percent());
            },
            "the lesser of the clips kept and the frames kept, percent")
        .def(
            "to_json", [](const graph_handle& g) { return motion::graph_json(g.file); },
            "The graph JSON (docs/graph-format.md).")
        .def(
            "save",
            [](const graph_handle& g, const std::filesystem::path& path) {
                motion::save_graph_json(g.file, path);
            },
            "path"_a, "Writes the graph JSON, the clips' sources relative to its folder.")
        .def("__repr__", [](const graph_handle& g) {
            return "<Graph: " + std::to_string(g.file.graph.clips.size()) + " clips, " +
                   std::to_string(g.file.graph.nodes.size()) + " nodes, " +
                   std::to_string(g.file.graph.transitions.size()) + " transitions>";
        });
    m.def(
        "load_graph",
        [](const std::filesystem::path& path) {
            return graph_handle{motion::load_graph_json(path), {}};
        },
        "path"_a, "Reads a graph JSON written by build_graph(...).save or `graphbuild build`.");
    m.def(
        "build_graph",
        [](const std::vector<motion::clip>& clips, const std::optional<motion::metric>& metric,
           const std::optional<motion::graph_build_settings>& given, const py::kwargs& kwargs) {
            py::object settings = py::cast(given.value_or(motion::graph_build_settings{}));
            apply_settings(settings, kwargs, "build_graph");
            auto chosen_settings = settings.cast<motion::graph_build_settings>();
            // As graphbuild build: a longer blend alone takes the bridges' longest blend with it.
            if (kwargs.contains("blend_seconds") && !kwargs.contains("bridge_blend_seconds"))
                chosen_settings.bridge_blend_seconds =
                    std::max(chosen_settings.bridge_blend_seconds, chosen_settings.blend_seconds);
            const motion::metric chosen = metric_or_default(metric);
            py::gil_scoped_release unlocked;
            motion::graph_build_result built = motion::build_motion_graph(clips, chosen, chosen_settings);
            return graph_handle{{std::move(built.graph), chosen_settings, built.report},
                                std::move(built.candidates)};
        },
        "clips"_a, "metric"_a = py::none(), "settings"_a = py::none(),
        "Builds the motion graph over clips of one skeleton; keyword arguments set GraphBuildSettings' "
        "fields "
        "(build_graph(clips, blend_seconds=0.4); a longer blend_seconds alone lengthens bridge_blend_seconds "
        "with it, as graphbuild build does). Raises RuntimeError for a graph with no transitions.");

    py::class_<motion::synthesis_result>(m, "Walk", "A walk through a graph: the motion and what it played.")
        .def_readonly("motion", &motion::synthesis_result::motion,
                      "on the first clip's skeleton, at the graph's rate")
        .def(
            "log",
            [](const motion::synthesis_result& w, const graph_handle& g) {
                std::ostringstream out;
                motion::write_walk_log(w.log, g.file.graph, out);
                return out.str();
            },
            "graph"_a, "What the walk played, segment by segment, as walk-log JSON (docs/graph-format.md).");
    m.def(
        "synthesize",
        [](const graph_handle& g, const std::optional<std::vector<motion::clip>>& clips, double seconds,
           std::uint64_t seed, bool foot_lock, const std::optional<std::filesystem::path>& graph_path) {
            motion::synthesis_settings s;
            s.seconds = seconds;
            s.seed = seed;
            s.foot_lock = foot_lock;
            s.validate();
            std::vector<motion::clip> played;
            if (clips) {
                const auto& graph_clips = g.file.graph.clips;
                if (clips->size() != graph_clips.size())
                    throw py::value_error("the graph has " + std::to_string(graph_clips.size()) + " clips, " +
                                          std::to_string(clips->size()) + " were given");
                for (std::size_t k = 0; k < clips->size(); ++k) {
                    if ((*clips)[k].name != graph_clips[k].name)
                        throw py::value_error("clip " + std::to_string(k) + " is '" + (*clips)[k].name +
                                              "'; the graph's is '" + graph_clips[k].name + "'");
                    played.push_back(motion::at_rate((*clips)[k], g.file.graph.scoring_metric.fps));
                }
            } else {
                if (!graph_path)
                    throw py::value_error("synthesize needs the graph's clips, or graph_path to read them");
                played = motion::load_graph_clips(g.file.graph, *graph_path);
            }
            py::gil_scoped_release unlocked;
            return motion::synthesize(g.file.graph, played, s);
        },
        "graph"_a, "clips"_a = py::none(), "seconds"_a = 10.0, "seed"_a = 1, "foot_lock"_a = true,
        "graph_path"_a = py::none(),
        "A random walk through the graph with planted feet, as `graphbuild synth`: the clips the graph was "
        "built from (in its order), or graph_path to read them from the graph's sources.");

    // Experiments and fitting.
    py::class_<motion::experiment>(m, "Votes", "A perceptual experiment's votes file (docs/votes.md).")
        .def_readonly("clips", &motion::experiment::clips)
        .def_property_readonly("trials", [](const motion::experiment& e) { return e.trials.size(); });
    m.def(
        "load_votes", [](const std::filesystem::path& path) { return motion::load_experiment(path); },
        "path"_a, "Reads a votes file.");
    m.def(
        "distance_table",
        [](const motion::experiment& votes) {
            const motion::distance_table t = motion::make_distance_table(votes);
            doubles out({t.distance.rows(), t.distance.cols()});
            for (Eigen::Index i = 0; i < t.distance.rows(); ++i)
                for (Eigen::Index j = 0; j < t.distance.cols(); ++j)
                    *out.mutable_data(i, j) = t.distance(i, j);
            return out;
        },
        "votes"_a,
        "1 - chosen / shown per clip pair (NaN where never shown together), as `graphbuild table`.");
    py::class_<motion::fit_result>(m, "FitResult", "A metric fitted to votes.")
        .def_readonly("metric", &motion::fit_result::fitted)
        .def_readonly("loss", &motion::fit_result::loss)
        .def_readonly("spearman", &motion::fit_result::spearman)
        .def_readonly("pearson", &motion::fit_result::pearson)
        .def_readonly("log_likelihood", &motion::fit_result::log_likelihood)
        .def_readonly("cv_log_likelihood", &motion::fit_result::cv_log_likelihood)
        .def_readonly("cv_spearman", &motion::fit_result::cv_spearman)
        .def_property_readonly(
            "measure", [](const motion::fit_result& r) { return std::string(motion::measure_name(r.kind)); });
    m.def(
        "fit",
        [](const std::vector<motion::clip>& clips, const motion::experiment& votes,
           const std::string& measure, const std::string& objective, int rounds, int starts, int folds,
           std::uint64_t seed, int threads, const std::optional<motion::metric>& base) {
            const auto kind = motion::measure_kind_named(measure);
            if (!kind)
                throw motion::settings_error("measure",
                                             "must be square, abs, sigmoid or power, not '" + measure + "'");
            if (objective != "votes" && objective != "table")
                throw motion::settings_error("objective", "must be votes or table, not '" + objective + "'");
            if (rounds < 1 || rounds > 20) throw motion::settings_error("rounds", "must be in [1, 20]");
            motion::fit_options options;
            options.kind = *kind;
            options.objective =
                objective == "votes" ? motion::fit_objective::votes : motion::fit_objective::table;
            options.starts = starts;
            options.folds = folds;
            options.seed = seed;
            options.threads = threads;
            options.validate();
            // The votes' clips, in their order, by name.
            std::vector<motion::clip> ordered;
            for (const auto& name : votes.clips) {
                const auto found = std::find_if(clips.begin(), clips.end(),
                                                [&](const motion::clip& c) { return c.name == name; });
                if (found == clips.end())
                    throw motion::input_error(
                        "votes", "names clip '" + name + "', which is not among the clips given");
                ordered.push_back(*found);
            }
            if (votes.trials.empty()) throw motion::input_error("votes", "has no trials to fit");
            const motion::metric chosen = metric_or_default(base);
            py::gil_scoped_release unlocked;
            return motion::fit_metric_in_rounds(ordered, votes, chosen, options, rounds).back();
        },
        "clips"_a, "votes"_a, "measure"_a = "abs", "objective"_a = "votes", "rounds"_a = 3, "starts"_a = 1000,
        "folds"_a = 5, "seed"_a = 1, "threads"_a = 0, "base"_a = py::none(),
        "Fits the metric's weights and measure to the votes, as `graphbuild fit --measure M` (its last "
        "round).");
}
