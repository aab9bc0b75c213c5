#include <motion/input_error.hpp>

namespace motion {
namespace {

std::string located(const std::string& file, int line, int column, const std::string& message) {
    std::string where = file;
    if (line > 0) where += ":" + std::to_string(line);
    if (line > 0 && column > 0) where += ":" + std::to_string(column);
    return where + ": " + message;
}

}  // namespace

input_error::input_error(std::string file, int line, int column, std::string message)
    : std::runtime_error(located(file, line, column, message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      message_(std::move(message)) {}

input_error::input_error(std::string file, std::string message)
    : input_error(std::move(file), 0, 0, std::move(message)) {}

}  // namespace motion
