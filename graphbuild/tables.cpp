#include "tables.hpp"

#include <cmath>
#include <ostream>

namespace graphbuild {

void write_table_csv(std::ostream& out, const std::vector<std::string>& names, const Eigen::MatrixXd& table) {
    out << "clip";
    for (const auto& n : names) out << ',' << n;
    out << '\n';
    for (Eigen::Index a = 0; a < table.rows(); ++a) {
        out << names[static_cast<std::size_t>(a)];
        for (Eigen::Index b = 0; b < table.cols(); ++b) {
            out << ',';
            if (std::isfinite(table(a, b))) out << nlohmann::json(table(a, b)).dump();
        }
        out << '\n';
    }
}

nlohmann::ordered_json table_json(const Eigen::MatrixXd& table) {
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (Eigen::Index a = 0; a < table.rows(); ++a) {
        nlohmann::ordered_json row = nlohmann::ordered_json::array();
        for (Eigen::Index b = 0; b < table.cols(); ++b)
            row.push_back(std::isfinite(table(a, b)) ? nlohmann::ordered_json(table(a, b))
                                                     : nlohmann::ordered_json(nullptr));
        rows.push_back(std::move(row));
    }
    return rows;
}

}  // namespace graphbuild
