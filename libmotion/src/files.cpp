#include <fstream>
#include <motion/files.hpp>
#include <motion/input_error.hpp>
#include <random>
#include <sstream>
#include <system_error>

namespace motion {

std::string read_text_file(const std::filesystem::path& path) {
    std::error_code error;
    if (std::filesystem::is_directory(path, error))
        throw input_error(path.string(), "is a folder, not a file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw input_error(path.string(), "cannot open file");
    std::stringstream text;
    text << in.rdbuf();
    if (in.bad()) throw input_error(path.string(), "cannot read file");
    return text.str();
}

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
    // A random suffix keeps two processes writing the same output from clobbering each other's
    // temporary file; the rename is atomic on one filesystem.
    std::random_device entropy;
    auto temporary = path;
    temporary += ".tmp" + std::to_string(entropy() % 1000000);
    auto discard = [&] {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
    };
    try {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out) throw input_error(path.string(), "cannot open for writing");
        write(out);
        out.flush();
        if (!out) throw input_error(path.string(), "write failed");
        out.close();
        std::error_code error;
        std::filesystem::rename(temporary, path, error);
        if (error)
            throw input_error(path.string(),
                              "cannot rename the finished file into place: " + error.message());
    } catch (...) {
        discard();
        throw;
    }
}

}  // namespace motion
