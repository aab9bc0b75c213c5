#include "inputs.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <map>
#include <motion/bvh.hpp>
#include <motion/files.hpp>
#include <motion/input_error.hpp>
#include <sstream>

namespace graphbuild {
namespace {

std::vector<std::filesystem::path> bvh_files_below(const std::filesystem::path& folder) {
    std::vector<std::filesystem::path> found;
    std::error_code error;
    // Symbolic links to folders are not followed, so a link loop cannot make the walk endless.
    for (auto it = std::filesystem::recursive_directory_iterator(folder, error);
         !error && it != std::filesystem::recursive_directory_iterator(); it.increment(error))
        if (it->is_regular_file() && it->path().extension() == ".bvh") found.push_back(it->path());
    if (error) throw motion::input_error(folder.string(), "cannot read this folder: " + error.message());
    if (found.empty()) throw motion::input_error(folder.string(), "no .bvh files in this folder");
    std::sort(found.begin(), found.end());
    return found;
}

}  // namespace

std::vector<std::filesystem::path> clip_files(const std::vector<std::string>& inputs) {
    std::vector<std::filesystem::path> files;
    for (const auto& input : inputs) {
        if (input.starts_with('@')) {
            const std::filesystem::path list = input.substr(1);
            std::istringstream lines(motion::read_text_file(list));
            int count = 0, number = 0;
            for (std::string line; std::getline(lines, line);) {
                ++number;
                if (!line.empty() && line.back() == '\r') line.pop_back();
                if (line.empty() || line.front() == '#') continue;
                const std::filesystem::path path(line);
                files.push_back(path.is_absolute() ? path : list.parent_path() / path);
                // Named here, with the list's line: read later, it would be a file out of nowhere.
                std::error_code error;
                if (!std::filesystem::exists(files.back(), error))
                    throw motion::input_error(list.string(), number, 1,
                                              files.back().string() + ": no such file");
                ++count;
            }
            if (count == 0) throw motion::input_error(list.string(), "lists no files");
            continue;
        }
        std::error_code error;
        if (std::filesystem::is_directory(input, error)) {
            const auto found = bvh_files_below(input);
            files.insert(files.end(), found.begin(), found.end());
        } else {
            files.emplace_back(input);
        }
    }
    return files;
}

std::map<std::string, std::filesystem::path> files_by_clip_name(
    const std::vector<std::filesystem::path>& files,
    const std::function<std::string(const std::filesystem::path&)>& name_of) {
    std::map<std::string, std::filesystem::path> named;
    for (const auto& file : files) {
        const auto [at, fresh] = named.emplace(name_of(file), file);
        if (fresh) continue;
        std::error_code error;
        if (file == at->second || std::filesystem::equivalent(file, at->second, error))
            throw motion::input_error(
                file.string(), file == at->second ? "is given twice"
                                                  : "is given twice (also as " + at->second.string() + ")");
        throw motion::input_error(file.string(), "has the base name of " + at->second.string() +
                                                     "; clips are known by their base names, so rename one");
    }
    return named;
}

std::vector<motion::clip> load_clips(const std::vector<std::filesystem::path>& files, int threads) {
    files_by_clip_name(files, [](const std::filesystem::path& file) { return file.stem().string(); });
    return motion::load_bvh_files(files, threads);
}

int start_clip_index(const motion::motion_graph& graph, const std::string& name) {
    const auto found =
        std::find_if(graph.clips.begin(), graph.clips.end(), [&](const auto& c) { return c.name == name; });
    if (found == graph.clips.end())
        throw CLI::ValidationError("--start-clip", "no clip of the graph is named '" + name + "'");
    return static_cast<int>(found - graph.clips.begin());
}

int start_node_index(const motion::motion_graph& graph, int clip, const std::string& clip_name, int frame) {
    const auto node = std::find_if(graph.nodes.begin(), graph.nodes.end(),
                                   [&](const auto& n) { return n.clip == clip && n.frame >= frame; });
    if (node == graph.nodes.end())
        throw CLI::ValidationError("--start-frame", "clip '" + clip_name + "' has no node at or after it");
    return static_cast<int>(node - graph.nodes.begin());
}

}  // namespace graphbuild
