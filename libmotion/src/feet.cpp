#include <algorithm>
#include <cmath>
#include <motion/feet.hpp>
#include <motion/input_error.hpp>
#include <motion/settings_error.hpp>

namespace motion {
namespace {

/// A leg read up from its toe joint; false when the chain is too short.
bool leg_from_toe_joint(const clip& c, const world_motion& world, int toe_joint, leg& out) {
    const auto& points = c.skeleton.points;
    out.name = points[toe_joint].name;
    out.toe_joint = toe_joint;
    out.ankle = points[toe_joint].parent;
    if (out.ankle < 0) return false;
    out.knee = points[out.ankle].parent;
    if (out.knee < 0) return false;
    out.hip = points[out.knee].parent;
    if (out.hip < 0) return false;
    // The toe point: the toe joint or one of its end sites, whichever is lower on average.
    out.toe = toe_joint;
    double lowest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < c.points(); ++k) {
        if (k != toe_joint && !(points[k].parent == toe_joint && points[k].end_site)) continue;
        double sum = 0;
        for (int f = 0; f < world.frames; ++f) sum += world.positions_at(f)[k].y();
        if (sum < lowest) {
            lowest = sum;
            out.toe = k;
        }
    }
    return true;
}

std::string source_of(const clip& c) {
    return c.source.empty() ? c.name : c.source;
}

}  // namespace

std::vector<leg> find_legs(const clip& c, const world_motion& world) {
    const int pelvis = find_pelvis(c);
    const auto& points = c.skeleton.points;
    // The branch of a point: the pelvis' child it lies below.
    const auto branch = [&](int k) {
        while (k >= 0 && points[k].parent != pelvis) k = points[k].parent;
        return k;
    };
    std::vector<int> ends;
    for (int k = 0; k < c.points(); ++k)
        if (points[k].end_site && branch(k) >= 0 && c.skeleton.is_at_or_below(k, pelvis)) ends.push_back(k);
    std::stable_sort(ends.begin(), ends.end(), [&](int x, int y) {
        return world.positions_at(0)[x].y() < world.positions_at(0)[y].y();
    });
    std::vector<leg> legs;
    std::vector<int> branches;
    for (const int end : ends) {
        if (std::find(branches.begin(), branches.end(), branch(end)) != branches.end()) continue;
        leg l;
        if (!leg_from_toe_joint(c, world, points[end].parent, l) || !c.skeleton.is_at_or_below(l.hip, pelvis))
            continue;
        legs.push_back(l);
        branches.push_back(branch(end));
        if (legs.size() == 2) break;
    }
    if (legs.size() != 2)
        throw input_error(source_of(c),
                          "no two legs found (two chains of hip, knee, ankle and toe below the pelvis, "
                          "ending lowest); name the toe joints");
    // Left before right, by name, so that the order does not depend on the pose.
    std::sort(legs.begin(), legs.end(), [](const leg& a, const leg& b) { return a.name < b.name; });
    return legs;
}

std::vector<leg> legs_named(const clip& c, const world_motion& world,
                            const std::vector<std::string>& toe_joints) {
    std::vector<leg> legs;
    for (const auto& name : toe_joints) {
        const auto k = c.skeleton.find(name);
        if (!k || c.skeleton.points[*k].end_site)
            throw input_error(source_of(c), "'" + name + "' is not a joint of this skeleton");
        leg l;
        if (!leg_from_toe_joint(c, world, *k, l))
            throw input_error(source_of(c), "'" + name + "' has no ankle, knee and hip above it");
        legs.push_back(l);
    }
    return legs;
}

void contact_settings::validate() const {
    const auto require = [](bool ok, const char* field, const std::string& must) {
        if (!ok) throw settings_error(field, "must be " + must);
    };
    require(std::isfinite(height) && height > 0 && height < 1, "height", "in (0, 1) length units");
    require(std::isfinite(release_height) && release_height >= height && release_height < 1, "release_height",
            "in [height, 1) length units");
    require(std::isfinite(speed) && speed > 0 && speed < 100, "speed", "in (0, 100) length units per second");
    require(std::isfinite(release_speed) && release_speed >= speed && release_speed < 100, "release_speed",
            "in [speed, 100) length units per second");
    require(min_frames >= 1 && min_frames <= 1000, "min_frames", "in [1, 1000]");
}

double floor_height(const world_motion& world, const std::vector<leg>& legs) {
    std::vector<double> heights;
    for (const auto& l : legs)
        for (int f = 0; f < world.frames; ++f) heights.push_back(world.positions_at(f)[l.toe].y());
    if (heights.empty()) return 0;
    const auto at =
        heights.begin() + static_cast<std::ptrdiff_t>(0.02 * static_cast<double>(heights.size() - 1));
    std::nth_element(heights.begin(), at, heights.end());
    return *at;
}

std::vector<std::vector<bool>> foot_contacts(const clip& c, const world_motion& world,
                                             const std::vector<leg>& legs, const contact_settings& settings) {
    settings.validate();
    const double unit = auto_length_unit(c.skeleton, find_pelvis(c));
    const double floor = floor_height(world, legs);
    std::vector<std::vector<bool>> contacts;
    for (const auto& l : legs) {
        std::vector<bool> planted(world.frames, false);
        const auto speed = [&](int f) {
            const int before = std::max(f - 1, 0), after = std::min(f + 1, world.frames - 1);
            if (after == before) return 0.0;
            const Eigen::Vector3d d = world.positions_at(after)[l.toe] - world.positions_at(before)[l.toe];
            return std::hypot(d.x(), d.z()) / ((after - before) * world.frame_time) / unit;
        };
        bool down = false;
        for (int f = 0; f < world.frames; ++f) {
            const double height = (world.positions_at(f)[l.toe].y() - floor) / unit;
            const double moving = speed(f);
            down = down ? height <= settings.release_height && moving <= settings.release_speed
                        : height <= settings.height && moving <= settings.speed;
            planted[f] = down;
        }
        // Contacts shorter than min_frames are noise, not steps.
        for (int f = 0; f < world.frames;) {
            if (!planted[f]) {
                ++f;
                continue;
            }
            int end = f;
            while (end < world.frames && planted[end]) ++end;
            if (end - f < settings.min_frames) std::fill(planted.begin() + f, planted.begin() + end, false);
            f = end;
        }
        contacts.push_back(std::move(planted));
    }
    return contacts;
}

}  // namespace motion
