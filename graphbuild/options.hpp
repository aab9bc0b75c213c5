#pragma once
// Options that several subcommands share.

#include <motion/metric.hpp>
#include <string>

namespace graphbuild {

/// The metric from --metric, or the built-in default when the option is empty.
inline motion::metric metric_from_option(const std::string& path) {
    return path.empty() ? motion::default_metric() : motion::load_metric(path);
}

}  // namespace graphbuild
