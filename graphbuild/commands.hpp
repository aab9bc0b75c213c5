#pragma once
// The graphbuild subcommands. Each adds itself to the app and runs through the callback it sets.

#include <CLI/CLI.hpp>

namespace graphbuild {

void add_info_command(CLI::App& app);
void add_fk_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_matrix_command(CLI::App& app);
void add_build_command(CLI::App& app);
void add_synth_command(CLI::App& app);
void add_path_command(CLI::App& app);
void add_inspect_command(CLI::App& app);
void add_evaluate_command(CLI::App& app);
void add_period_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_distances_command(CLI::App& app);
void add_design_command(CLI::App& app);
void add_table_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_fit_command(CLI::App& app);
void add_experiment_command(CLI::App& app);
void add_view_command(CLI::App& app);

}  // namespace graphbuild
