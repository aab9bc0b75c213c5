// graphbuild: motion graphs from BVH clips with a perceptual metric. See docs/cli.md.

#include <iostream>
#include <motion/graph_builder.hpp>
#include <motion/input_error.hpp>

#include "commands.hpp"

int main(int argc, char** argv) {
    CLI::App app{"graphbuild: motion graphs from BVH clips, scored by a perceptual metric"};
    app.require_subcommand(1);
    graphbuild::add_info_command(app);
    graphbuild::add_fk_command(app);
    graphbuild::add_matrix_command(app);
    graphbuild::add_build_command(app);
    graphbuild::add_synth_command(app);
    graphbuild::add_inspect_command(app);
    graphbuild::add_period_command(app);
    graphbuild::add_compare_command(app);
    graphbuild::add_distances_command(app);
    graphbuild::add_design_command(app);
    graphbuild::add_table_command(app);
    graphbuild::add_simulate_command(app);
    graphbuild::add_fit_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const motion::input_error& e) {
        std::cerr << "graphbuild: error: " << e.what() << "\n";
        return 1;
    } catch (const motion::build_error& e) {
        std::cerr << "graphbuild: error: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "graphbuild: internal error: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
