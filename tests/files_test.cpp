// Reading within bounds, and writing outputs that never clobber, never half-write and never
// replace a device.

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <motion/files.hpp>
#include <motion/input_error.hpp>
#include <motion/limits.hpp>
#include <motion/resample.hpp>
#include <thread>

namespace {

namespace fs = std::filesystem;

/// A fresh, empty folder for one test.
fs::path scratch(const std::string& name) {
    const fs::path folder = fs::temp_directory_path() / ("motion_files_test_" + name);
    fs::remove_all(folder);
    fs::create_directories(folder);
    return folder;
}

std::vector<std::string> names_in(const fs::path& folder) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder))
        names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

std::string error_of(const std::function<void()>& run) {
    try {
        run();
    } catch (const motion::input_error& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST_CASE("an output that is an input, or named twice, is refused before any work", "[files]") {
    const fs::path folder = scratch("clobber");
    std::ofstream(folder / "in.bvh") << "x";
    const std::string in = (folder / "in.bvh").string();
    CHECK(error_of([&] { motion::refuse_clobbering({in}, {in}); }) ==
          in + ": is also an input of this run; it would be overwritten");
    // The same file by another path.
    CHECK(error_of([&] { motion::refuse_clobbering({in}, {(folder / "." / "in.bvh").string()}); }) ==
          (folder / "." / "in.bvh").string() + ": is also an input of this run; it would be overwritten");
    const std::string out = (folder / "out.json").string();
    CHECK(error_of([&] {
              motion::refuse_clobbering({in}, {out, out});
          }) == out + ": is named twice as an output of this run");
    CHECK(error_of([&] { motion::refuse_clobbering({in, ""}, {out, "-", ""}); }) == "no error");
    // Two outputs on standard output would run together.
    CHECK(error_of([&] {
              motion::refuse_clobbering({in}, {"-", out, "-"});
          }) == "-: standard output is named twice as an output of this run");
}

TEST_CASE("an output whose folder is missing or is a file is refused before any work", "[files]") {
    const fs::path folder = scratch("unwritable");
    std::ofstream(folder / "file") << "x";
    const std::string missing = (folder / "no" / "g.json").string();
    CHECK(error_of([&] { motion::refuse_clobbering({}, {missing}); }) ==
          missing + ": cannot be written: the folder " + (folder / "no").string() + " does not exist");
    const std::string under_file = (folder / "file" / "g.json").string();
    CHECK(error_of([&] { motion::refuse_clobbering({}, {under_file}); }) ==
          under_file + ": cannot be written: " + (folder / "file").string() + " is not a folder");
    // A name without a folder is in the current one.
    CHECK(error_of([&] {
              motion::refuse_clobbering({}, {"g.json", (folder / "g.json").string()});
          }) == "no error");
}

TEST_CASE("several outputs are written all or none", "[files]") {
    const fs::path folder = scratch("all_or_none");
    motion::output_files outputs;
    outputs.add(folder / "a.txt", [](std::ostream& out) { out << "first"; });
    outputs.add(folder / "b.txt", [](std::ostream&) { throw motion::input_error("b", "cannot make it"); });
    CHECK_THROWS_AS(outputs.commit(), motion::input_error);
    CHECK(names_in(folder).empty());  // neither file, nor a temporary one

    motion::output_files good;
    good.add(folder / "a.txt", [](std::ostream& out) { out << "first"; });
    good.add(folder / "b.txt", [](std::ostream& out) { out << "second"; });
    good.commit();
    CHECK(names_in(folder) == std::vector<std::string>{"a.txt", "b.txt"});
    CHECK(motion::read_text_file(folder / "b.txt") == "second");
    // A folder in the way is an error, not a replaced folder.
    fs::create_directories(folder / "c");
    CHECK(error_of([&] {
              motion::write_file_atomically(folder / "c", [](std::ostream& out) { out << "x"; });
          }) == (folder / "c").string() + ": is a folder, not a file to write");
    CHECK(fs::is_directory(folder / "c"));
}

TEST_CASE("devices and FIFOs are written in place, never replaced", "[files]") {
    motion::write_file_atomically("/dev/null", [](std::ostream& out) { out << "gone"; });
    struct stat info {};
    REQUIRE(::stat("/dev/null", &info) == 0);
    CHECK(S_ISCHR(info.st_mode));

    const fs::path folder = scratch("fifo");
    const fs::path fifo = folder / "pipe";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    std::string read;
    std::thread reader([&] { read = motion::read_text_file(fifo); });
    motion::write_file_atomically(fifo, [](std::ostream& out) { out << "through the pipe"; });
    reader.join();
    CHECK(read == "through the pipe");
    REQUIRE(::stat(fifo.c_str(), &info) == 0);
    CHECK(S_ISFIFO(info.st_mode));
    CHECK(names_in(folder) == std::vector<std::string>{"pipe"});
}

TEST_CASE("a run ended by SIGTERM or SIGINT leaves no temporary file behind", "[files]") {
    for (const int signal : {SIGTERM, SIGINT}) {
        const fs::path folder = scratch("signal_" + std::to_string(signal));
        const pid_t child = ::fork();
        REQUIRE(child >= 0);
        if (child == 0) {
            motion::remove_temporaries_on_signals();
            motion::write_file_atomically(folder / "out.json", [&](std::ostream& out) {
                out << "half of it";
                out.flush();
                std::raise(signal);  // killed while writing
            });
            std::_Exit(0);
        }
        int status = 0;
        REQUIRE(::waitpid(child, &status, 0) == child);
        CHECK(WIFSIGNALED(status));
        CHECK(WTERMSIG(status) == signal);
        CHECK(names_in(folder).empty());
    }
}

TEST_CASE("input files are read up to the limit on their size", "[files]") {
    const fs::path folder = scratch("limit");
    std::ofstream(folder / "big.txt") << std::string(3 << 20, 'x');
    auto& limits = motion::process_input_limits();
    const auto saved = limits.max_file_bytes;
    limits.max_file_bytes = 2 << 20;
    const std::string message = error_of([&] { motion::read_text_file(folder / "big.txt"); });
    limits.max_file_bytes = saved;
    CHECK(message == (folder / "big.txt").string() +
                         ": larger than 2 MiB, the limit on input files (--max-file-mb raises it)");
    CHECK(motion::read_text_file(folder / "big.txt").size() == 3u << 20);
    // A regular file over the limit is refused unread (not read up to the limit: 512 MiB).
    std::ofstream(folder / "sparse.bvh").close();
    fs::resize_file(folder / "sparse.bvh", std::uintmax_t{1} << 40);
    const auto peak_kib = [] {
        rusage usage{};
        getrusage(RUSAGE_SELF, &usage);
        return usage.ru_maxrss;
    };
    const long peak_before = peak_kib();
    CHECK(error_of([&] { motion::read_text_file(folder / "sparse.bvh"); }) ==
          (folder / "sparse.bvh").string() +
              ": larger than 512 MiB, the limit on input files (--max-file-mb raises it)");
    CHECK(peak_kib() - peak_before < 64 << 10);
    fs::remove(folder / "sparse.bvh");
    CHECK(error_of([&] { motion::read_text_file(folder); }) == folder.string() + ": is a folder, not a file");
}

TEST_CASE("frame times written with six digits are the rate they round", "[files][resample]") {
    CHECK(motion::same_rate(0.0333333, 1.0 / 30));
    CHECK(motion::same_rate(0.008333, 1.0 / 120));
    CHECK(motion::same_rate(0.016667, 1.0 / 60));
    CHECK(!motion::same_rate(1.0 / 30, 1.0 / 60));
    CHECK(!motion::same_rate(0.0333, 1.0 / 30));  // 0.1 % off: another rate
}
