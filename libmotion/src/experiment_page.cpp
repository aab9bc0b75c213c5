#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <motion/experiment_page.hpp>
#include <motion/files.hpp>
#include <motion/input_error.hpp>
#include <motion/settings_error.hpp>
#include <nlohmann/json.hpp>
#include <string_view>

#include "experiment_page_files.hpp"
#include "web_page.hpp"

namespace motion {
namespace {

using json = nlohmann::ordered_json;

/// The clip as the page draws it: bones between the points at or below the pelvis, positions
/// per frame in length units, the average travel taken out and turned to walk toward +X.
json page_motion(const clip& original, double fps) {
    const detail::page_figure figure = detail::make_page_figure(original, fps);
    const clip& c = figure.motion;
    const world_motion& m = figure.world;
    const double unit = figure.unit;
    const auto pelvis_at = [&](int f) { return m.positions_at(f)[figure.pelvis]; };
    const Eigen::Vector3d travel = pelvis_at(c.frames - 1) - pelvis_at(0);
    // Turned so that the travel points along +X; a walk on the spot keeps its heading.
    const double heading =
        std::hypot(travel.x(), travel.z()) > 0.5 * unit ? std::atan2(travel.z(), travel.x()) : 0;
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitY()).toRotationMatrix();
    json positions = json::array();
    for (int f = 0; f < c.frames; ++f) {
        const double along = c.frames > 1 ? static_cast<double>(f) / (c.frames - 1) : 0;
        Eigen::Vector3d centre = pelvis_at(0) + along * travel;
        centre.y() = figure.floor;
        for (const int k : figure.points) {
            const Eigen::Vector3d p = turn * (m.positions_at(f)[k] - centre) / unit;
            for (int axis = 0; axis < 3; ++axis) positions.push_back(detail::rounded_for_page(p[axis]));
        }
    }
    return {{"frames", c.frames},
            {"points", figure.points.size()},
            {"bones", figure.bones},
            {"positions", std::move(positions)}};
}

/// FNV-1a of the plan: the page keeps its answers under this, so two plans never mix.
std::string plan_id(std::string_view text) {
    std::uint64_t hash = 14695981039346656037ull;
    for (const char ch : text) hash = (hash ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
    return hex;
}

}  // namespace

void experiment_page_settings::validate() const {
    if (break_every < 0 || break_every > 100000)
        throw settings_error("break_every", "must be in [0, 100000]");
    if (!(std::isfinite(fps) && fps >= 1 && fps <= 240)) throw settings_error("fps", "must be in [1, 240]");
    if (three_js.empty()) throw settings_error("three_js", "must name three.js's file");
}

void write_experiment_page(const experiment& plan, const std::string& plan_source,
                           const std::vector<clip>& clips, const std::filesystem::path& folder,
                           const experiment_page_settings& settings) {
    settings.validate();
    if (clips.size() != plan.clips.size())
        throw input_error(plan_source, "has " + std::to_string(plan.clips.size()) + " clips but " +
                                           std::to_string(clips.size()) + " were given");
    if (plan.trials.empty()) throw input_error(plan_source, "has no trials");
    for (std::size_t t = 0; t < plan.trials.size(); ++t)
        if (!plan.trials[t].chosen[0].empty())
            throw input_error(plan_source, "trials[" + std::to_string(t) +
                                               "].chosen: a plan has no choices yet; this is a votes file "
                                               "(give the plan from graphbuild design)");
    const std::string three = detail::read_three_js(settings.three_js);

    json trials = json::array();
    for (const auto& t : plan.trials) trials.push_back({{"shown", t.shown}});
    json motions = json::object();
    double height = 0;
    for (std::size_t k = 0; k < clips.size(); ++k) {
        json motion = page_motion(clips[k], settings.fps);
        const auto& p = motion["positions"];
        for (std::size_t y = 1; y < p.size(); y += 3) height = std::max(height, p[y].get<double>());
        motions[plan.clips[k]] = std::move(motion);
    }
    const std::string plan_text = experiment_to_json(plan);
    const json page{{"id", plan_id(plan_text)},     {"break_every", settings.break_every},
                    {"fps", settings.fps},          {"height", height > 0 ? height : 1.0},
                    {"clips", plan.clips},          {"trials", std::move(trials)},
                    {"motions", std::move(motions)}};

    detail::write_page_folder(folder, detail::experiment_page_files, three, "EXPERIMENT", page);
}

}  // namespace motion
