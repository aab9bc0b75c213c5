#pragma once
// The graph JSON (docs/graph-format.md, docs/graph.schema.json) and the DOT export.

#include <filesystem>
#include <iosfwd>
#include <motion/metric.hpp>
#include <string>
#include <vector>

#include "motion_graph.hpp"

namespace graphbuild {

struct graph_clip {
    std::string name;
    std::string source;  ///< the BVH path as given to `build`
    int frames = 0;      ///< at the metric's rate
    double frame_time = 0;
};

/// How the graph was built, for the record.
struct build_settings {
    double threshold = 0;
    std::optional<double> percentile;
    int radius = 1;
    int slope_limit = 2;
    std::optional<int> cap_per_pair;
    std::uint64_t pairs_scored = 0;
    std::uint64_t minima_found = 0;
};

struct graph_document {
    motion::metric metric;
    std::vector<graph_clip> clips;
    build_settings settings;
    motion_graph graph;
    pruning_summary pruning;
};

/// Writes the graph as JSON, one element at a time (no whole document in memory): same
/// document, same bytes.
void write_json(const graph_document& doc, std::ostream& out);
/// The same as a string.
std::string to_json(const graph_document& doc);

/// Reads a graph JSON written by to_json. Throws motion::input_error naming the file and field.
graph_document load_graph_json(const std::filesystem::path& path);

/// The graph for Graphviz: one node per graph node, labelled clip:frame; clip edges black,
/// transitions red with their cost.
void write_dot(const graph_document& doc, std::ostream& out);

}  // namespace graphbuild
