#pragma once
// Errors in what a user hands the toolkit (files, configs, options). Programmer errors are
// assertions instead; nothing here is for those.

#include <stdexcept>
#include <string>

namespace motion {

/// A problem with an input: which file, where in it (line and column from 1; 0 when not
/// known), and what was expected. what() reads "file:line:column: message", the usual
/// compiler form, so editors and CI logs link straight to the spot.
class input_error : public std::runtime_error {
  public:
    input_error(std::string file, int line, int column, std::string message);
    /// An error about a whole file or a config field, with no position in the text.
    input_error(std::string file, std::string message);

    const std::string& file() const { return file_; }
    int line() const { return line_; }
    int column() const { return column_; }
    /// The message alone, without the location.
    const std::string& message() const { return message_; }

  private:
    std::string file_;
    int line_ = 0;
    int column_ = 0;
    std::string message_;
};

}  // namespace motion
