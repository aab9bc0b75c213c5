#pragma once
// Square tables of clip-pair values (clip distances, perceptual distances) as CSV and JSON.

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace graphbuild {

/// A header row "clip,<names>", then a row per clip: its name and its values, empty where NaN
/// (a missing value).
void write_table_csv(std::ostream& out, const std::vector<std::string>& names, const Eigen::MatrixXd& table);

/// Rows of values, null where NaN.
nlohmann::ordered_json table_json(const Eigen::MatrixXd& table);

}  // namespace graphbuild
