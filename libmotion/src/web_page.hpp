#pragma once
// What the web pages (the experiment, the viewer) share: the figure they draw of a clip (its
// points from the pelvis down, joined by bones, at the page's rate) and how a page's folder is
// written.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <motion/clip.hpp>
#include <motion/files.hpp>
#include <motion/input_error.hpp>
#include <motion/kinematics.hpp>
#include <motion/resample.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace motion::detail {

struct page_figure {
    clip motion;                   ///< at the page's rate
    world_motion world;            ///< its forward kinematics
    int pelvis = 0;                ///< a point of the clip
    double unit = 1;               ///< its length unit, file units
    std::vector<int> points;       ///< the clip's points at or below the pelvis, in order
    nlohmann::ordered_json bones;  ///< [child, parent] pairs, as indices into points
    double floor = 0;              ///< the lowest height a drawn point reaches, file units
};

inline page_figure make_page_figure(const clip& original, double fps) {
    page_figure f;
    f.motion = at_rate(original, fps);
    f.world = forward_kinematics(f.motion);
    f.pelvis = find_pelvis(f.motion);
    f.unit = auto_length_unit(f.motion.skeleton, f.pelvis);
    const skeleton& s = f.motion.skeleton;
    std::vector<int> index(s.size(), -1);
    for (int k = 0; k < s.size(); ++k)
        if (s.is_at_or_below(k, f.pelvis)) {
            index[k] = static_cast<int>(f.points.size());
            f.points.push_back(k);
        }
    f.bones = nlohmann::ordered_json::array();
    for (const int k : f.points)
        if (k != f.pelvis) f.bones.push_back({index[k], index[s.points[k].parent]});
    f.floor = std::numeric_limits<double>::infinity();
    for (int frame = 0; frame < f.motion.frames; ++frame)
        for (const int k : f.points) f.floor = std::min(f.floor, f.world.positions_at(frame)[k].y());
    return f;
}

/// The text of three.js (a script that defines THREE) to copy into a page; throws input_error
/// naming a file that cannot be read or is not three.js.
inline std::string read_three_js(const std::filesystem::path& path) {
    std::string three = read_text_file(path);
    if (three.find("THREE") == std::string::npos)
        throw input_error(path.string(), "is not three.js (no THREE in it)");
    return three;
}

/// Writes a page into `folder` (made if missing): its own files (name, text), three.js, and
/// motions.js setting `window.<variable>` to `data`. All or nothing (output_files; a folder it
/// made is removed again when the files fail); throws input_error naming a folder that cannot be
/// made.
template <class Files>
void write_page_folder(const std::filesystem::path& folder, const Files& files, const std::string& three,
                       std::string_view variable, const nlohmann::ordered_json& data) {
    std::error_code error;
    const bool made = std::filesystem::create_directories(folder, error);
    if (error || !std::filesystem::is_directory(folder))
        throw input_error(folder.string(), "cannot be made a folder for the page" +
                                               (error ? " (" + error.message() + ")" : std::string()));
    output_files outputs;
    for (const auto& [name, text] : files)
        outputs.add(folder / name, [text = text](std::ostream& out) { out << text; });
    outputs.add(folder / "three.min.js", [&](std::ostream& out) { out << three; });
    outputs.add(folder / "motions.js",
                [&](std::ostream& out) { out << "window." << variable << " = " << data.dump() << ";\n"; });
    try {
        outputs.commit();
    } catch (...) {
        // Only the folder itself: create_directories may have made its parents too, left as they are.
        if (made) std::filesystem::remove(folder, error);
        throw;
    }
}

/// To a thousandth of the length unit: the pages' files stay small.
inline double rounded_for_page(double x) {
    return std::round(x * 1000) / 1000;
}

}  // namespace motion::detail
