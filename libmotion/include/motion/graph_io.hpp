#pragma once
// The graph file: a motion graph with how it was built, as JSON (docs/graph-format.md,
// docs/graph.schema.json), and the graph for Graphviz.

#include <filesystem>
#include <iosfwd>
#include <motion/graph_builder.hpp>
#include <motion/motion_graph.hpp>
#include <string>
#include <string_view>

namespace motion {

/// What a graph JSON holds: the graph, the settings it was built with and the build's report
/// (without its wall time, so that the same build writes the same bytes).
struct graph_file {
    motion_graph graph;
    graph_build_settings settings;
    graph_build_report report;
};

/// Writes the graph as JSON, one element at a time (no whole document in memory): same file,
/// same bytes.
void write_graph_json(const graph_file& file, std::ostream& out);
/// The same as a string.
std::string graph_json(const graph_file& file);
/// Writes it to `path` atomically (files.hpp), each clip's source made relative to the graph
/// file's folder (sources_relative_to), so that the graph and its clips move together.
void save_graph_json(const graph_file& file, const std::filesystem::path& path);

/// The clips with their sources relative to the folder of `graph_path` (where that can be said).
std::vector<graph_clip> sources_relative_to(std::vector<graph_clip> clips,
                                            const std::filesystem::path& graph_path);

/// Reads a graph JSON as write_graph_json writes it; `source` names it in errors. Throws
/// input_error naming the source and the field.
graph_file parse_graph_json(std::string_view text, const std::string& source);
graph_file load_graph_json(const std::filesystem::path& path);

/// The graph for Graphviz: one node per graph node, labelled clip:frame; clip edges black with
/// their frames, transitions red with their cost (bridges dashed).
void write_graph_dot(const motion_graph& graph, std::ostream& out);

}  // namespace motion
