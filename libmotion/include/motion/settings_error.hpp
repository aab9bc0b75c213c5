#pragma once
// A settings struct's validate() found a field out of its range.

#include <stdexcept>
#include <string>

namespace motion {

/// Names the field and what it must be. what() reads "field: message". A command line maps the
/// field to its option: `blend_seconds` is `--blend-seconds`.
class settings_error : public std::invalid_argument {
  public:
    settings_error(std::string field, std::string message)
        : std::invalid_argument(field + ": " + message),
          field_(std::move(field)),
          message_(std::move(message)) {}

    const std::string& field() const { return field_; }
    const std::string& message() const { return message_; }

  private:
    std::string field_;
    std::string message_;
};

}  // namespace motion
