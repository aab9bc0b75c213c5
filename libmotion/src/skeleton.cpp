#include <algorithm>
#include <motion/skeleton.hpp>

namespace motion {

int skeleton::joint_count() const {
    return static_cast<int>(
        std::count_if(points.begin(), points.end(), [](const auto& p) { return !p.end_site; }));
}

int skeleton::channel_count() const {
    int n = 0;
    for (const auto& p : points) n += static_cast<int>(p.channels.size());
    return n;
}

std::optional<int> skeleton::find(std::string_view name) const {
    for (int i = 0; i < size(); ++i)
        if (points[i].name == name) return i;
    return std::nullopt;
}

bool skeleton::is_at_or_below(int descendant, int ancestor) const {
    for (int k = descendant; k >= 0; k = points[k].parent)
        if (k == ancestor) return true;
    return false;
}

bool skeleton::same_structure(const skeleton& other, double offset_tolerance) const {
    if (size() != other.size()) return false;
    for (int i = 0; i < size(); ++i) {
        const auto& a = points[i];
        const auto& b = other.points[i];
        if (a.name != b.name || a.parent != b.parent || a.end_site != b.end_site ||
            a.channels != b.channels || (a.offset - b.offset).cwiseAbs().maxCoeff() > offset_tolerance)
            return false;
    }
    return true;
}

}  // namespace motion
