#include <iostream>
#include <motion/bvh.hpp>
#include <motion/files.hpp>
#include <motion/graph_io.hpp>
#include <motion/settings_error.hpp>
#include <motion/viewer_page.hpp>
#include <motion/walk_log.hpp>

#include "commands.hpp"
#include "inputs.hpp"
#include "options.hpp"

namespace graphbuild {

void add_view_command(CLI::App& app) {
    struct options {
        std::vector<std::string> files;
        std::string graph, log, out, three;
        motion::viewer_page_settings page;
    };
    auto opts = std::make_shared<options>();
    auto* cmd = app.add_subcommand(
        "view",
        "Write a web page that plays clips and walks side by side (and shows a graph and a walk's log)");
    cmd->add_option("files", opts->files, "BVH files, folders searched for .bvh files, or @LIST files")
        ->required();
    auto* graph = cmd->add_option("--graph", opts->graph,
                                  "graph JSON: its clip-by-clip transitions and coverage beside the motions");
    cmd->add_option("--log", opts->log,
                    "The walk log of the first file (synth --log, path --log); needs --graph")
        ->needs(graph);
    cmd->add_option("--out", opts->out, "The page's folder (made if missing; open its index.html)")
        ->required();
    cmd->add_option("--fps", opts->page.fps, "The rate the motions are drawn at (default 30)")
        ->check(number_in(1.0, 240.0));
    cmd->add_option("--three", opts->three,
                    "three.js to copy into the page (default " + opts->page.three_js.string() +
                        ", Debian's libjs-three)");
    cmd->callback([opts] {
        if (!opts->three.empty()) opts->page.three_js = opts->three;
        try {
            opts->page.validate();
        } catch (const motion::settings_error& e) {
            throw motion::settings_error(e.field() == "three_js" ? "--three" : "--" + e.field(), e.message());
        }
        const auto files = clip_files(opts->files);
        std::vector<std::filesystem::path> inputs(files.begin(), files.end());
        inputs.insert(inputs.end(), {opts->graph, opts->log, opts->page.three_js});
        motion::refuse_clobbering(inputs, {opts->out});
        motion::viewer_contents contents;
        contents.motions = motion::load_bvh_files(files, 0);
        if (!opts->graph.empty()) contents.graph = motion::load_graph_json(opts->graph).graph;
        if (!opts->log.empty()) {
            contents.log = motion::load_walk_log(opts->log);
            contents.log_source = opts->log;
        }
        motion::write_viewer_page(contents, opts->out, opts->page);
        std::cerr << "viewer written: open " << (std::filesystem::path(opts->out) / "index.html").string()
                  << " in a browser (" << files.size() << (files.size() == 1 ? " motion" : " motions")
                  << ")\n";
    });
}

}  // namespace graphbuild
