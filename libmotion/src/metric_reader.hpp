#pragma once
// The metric read from a JSON value, wherever it stands: metric.json, or inside a graph file.

#include <motion/metric.hpp>

#include "json_input.hpp"

namespace motion::detail {

/// Reads `field` as metric.json (docs/metric.md); errors name the field and its position.
metric read_metric(const json_field& field, std::string source);

}  // namespace motion::detail
