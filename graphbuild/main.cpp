// graphbuild: motion graphs from BVH clips with a perceptual metric. See docs/cli.md.
//
// Exit status: 0 done; 1 bad input (a file, a config, clips that make no graph) or out of memory;
// 2 bad usage (an option out of range, a missing argument); 3 a bug (an error no input should
// reach).

#include <iostream>
#include <motion/files.hpp>
#include <motion/graph_builder.hpp>
#include <motion/input_error.hpp>
#include <motion/limits.hpp>
#include <motion/process_group.hpp>
#include <motion/settings_error.hpp>
#include <new>
#include <string_view>

#include "commands.hpp"
#include "job.hpp"
#include "options.hpp"

#ifndef MOTIONGRAPH_VERSION
#define MOTIONGRAPH_VERSION "unknown"
#endif

namespace {

/// An error line on stderr in one write: under mpirun, the ranks' output is interleaved by the
/// write, and a line written in pieces can be cut by another rank's.
void tell(const std::string& line) {
    std::cerr << (line + "\n") << std::flush;
}

}  // namespace

int main(int argc, char** argv) {
    motion::remove_temporaries_on_signals();
    CLI::App app{"graphbuild: motion graphs from BVH clips, scored by a perceptual metric"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "graphbuild " MOTIONGRAPH_VERSION);
    auto& limits = motion::process_input_limits();
    std::uint64_t max_file_mb = limits.max_file_bytes >> 20;
    app.add_option("--max-file-mb", max_file_mb, "Largest input file read, MiB (default 512)")
        ->check(graphbuild::number_in(std::uint64_t{1}, std::uint64_t{1} << 24));
    app.add_option("--max-frames", limits.max_frames,
                   "Most frames of a clip, as read and after resampling (default 1000000)")
        ->check(graphbuild::number_in(1, 100'000'000));
    app.parse_complete_callback([&] { limits.max_file_bytes = max_file_mb << 20; });
    graphbuild::add_info_command(app);
    graphbuild::add_fk_command(app);
    graphbuild::add_export_command(app);
    graphbuild::add_matrix_command(app);
    graphbuild::add_build_command(app);
    graphbuild::add_synth_command(app);
    graphbuild::add_path_command(app);
    graphbuild::add_inspect_command(app);
    graphbuild::add_evaluate_command(app);
    graphbuild::add_period_command(app);
    graphbuild::add_compare_command(app);
    graphbuild::add_distances_command(app);
    graphbuild::add_design_command(app);
    graphbuild::add_table_command(app);
    graphbuild::add_simulate_command(app);
    graphbuild::add_fit_command(app);
    graphbuild::add_experiment_command(app);
    graphbuild::add_view_command(app);
    try {
        // CLI11 takes a mistyped command for a missing one ("A subcommand is required"). The
        // command follows the options of graphbuild itself, each with its value.
        int first = 1;
        for (; first < argc; ++first) {
            const std::string_view argument = argv[first];
            if (argument == "--max-file-mb" || argument == "--max-frames")
                ++first;  // its value
            else if (!argument.starts_with("--max-file-mb=") && !argument.starts_with("--max-frames="))
                break;
        }
        if (first < argc && argv[first][0] != '-') {
            try {
                app.get_subcommand(argv[first]);
            } catch (const CLI::OptionNotFound&) {
                std::string commands;
                for (const auto* command : app.get_subcommands([](const CLI::App*) { return true; }))
                    commands += (commands.empty() ? "" : ", ") + command->get_name();
                throw CLI::ExtrasError(
                    "unknown command '" + std::string(argv[first]) + "'; the commands are " + commands,
                    CLI::ExitCodes::ExtrasError);
            }
        }
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {
        return app.exit(e);  // --help, --version
    } catch (const CLI::ParseError& e) {
        std::cerr << "graphbuild: error: " << e.what()
                  << "\n(graphbuild --help, or graphbuild COMMAND --help)\n";
        return 2;
    } catch (const motion::settings_error& e) {
        tell("graphbuild: error: " + graphbuild::rank_prefix() + e.what());
        return graphbuild::leave_job(2);
    } catch (const motion::input_error& e) {
        tell("graphbuild: error: " + graphbuild::rank_prefix() + e.what());
        return graphbuild::leave_job(1);
    } catch (const motion::build_error& e) {
        tell("graphbuild: error: " + graphbuild::rank_prefix() + e.what());
        return graphbuild::leave_job(1);
    } catch (const motion::group_error& e) {
        // Every rank of an MPI job holds the same error: rank 0 tells it and ends the job, so that
        // a rank whose MPI is stuck too (out of memory) cannot hold it up.
        const int status = e.kind() == motion::failure_kind::settings ? 2
                           : e.kind() == motion::failure_kind::other  ? 3
                                                                      : 1;
        if (graphbuild::job_rank() != 0) return status;
        tell(
            (status == 3 ? "graphbuild: internal error (a bug; please report it): " : "graphbuild: error: ") +
            std::string(e.what()));
        return graphbuild::leave_job(status);
    } catch (const std::bad_alloc&) {
        tell("graphbuild: error: " + graphbuild::rank_prefix() + "out of memory");
        return graphbuild::leave_job(1);
    } catch (const std::exception& e) {
        tell("graphbuild: internal error (a bug; please report it): " + graphbuild::rank_prefix() + e.what());
        return graphbuild::leave_job(3);
    }
    return 0;
}
