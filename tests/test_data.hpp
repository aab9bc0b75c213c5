#pragma once
// Where the shared motion-capture data lives, and the list of its BVH files.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace test_data {

inline std::filesystem::path root() {
    return MOTION_DATA_DIR;
}

inline std::filesystem::path file(const std::string& relative) {
    return root() / relative;
}

/// Every .bvh file under the data folder, sorted, so test order is stable.
inline std::vector<std::filesystem::path> all_bvh_files() {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root()))
        if (entry.path().extension() == ".bvh") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

inline std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
}

}  // namespace test_data
