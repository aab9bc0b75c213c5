// Malformed BVH text: every case gets an input_error with the exact location and message.

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <motion/bvh.hpp>
#include <motion/input_error.hpp>

#include "test_data.hpp"

namespace {

// 9 channels; line numbers below refer to this text.
const std::string valid =
    "HIERARCHY\n"                                                                 // 1
    "ROOT Hips\n"                                                                 // 2
    "{\n"                                                                         // 3
    "  OFFSET 0 0 0\n"                                                            // 4
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"  // 5
    "  JOINT Spine\n"                                                             // 6
    "  {\n"                                                                       // 7
    "    OFFSET 0 10 0\n"                                                         // 8
    "    CHANNELS 3 Zrotation Xrotation Yrotation\n"                              // 9
    "    End Site\n"                                                              // 10
    "    {\n"                                                                     // 11
    "      OFFSET 0 5 0\n"                                                        // 12
    "    }\n"                                                                     // 13
    "  }\n"                                                                       // 14
    "}\n"                                                                         // 15
    "MOTION\n"                                                                    // 16
    "Frames: 2\n"                                                                 // 17
    "Frame Time: 0.0333333\n"                                                     // 18
    "0 90 0 0 0 0 0 0 0\n"                                                        // 19
    "1 90 0 10 0 0 5 0 0\n";                                                      // 20

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    return text.replace(at, from.size(), to);
}

struct error_case {
    const char* what;
    std::string text;
    std::string message;  // what() of the error, "file:line:column: message"
};

}  // namespace

TEST_CASE("the valid base text parses", "[bvh][errors]") {
    const auto c = motion::parse_bvh(valid, "t.bvh");
    CHECK(c.frames == 2);
    CHECK(c.skeleton.size() == 3);
}

TEST_CASE("malformed BVH gets an error naming the file, line, column and what was expected",
          "[bvh][errors]") {
    const std::vector<error_case> cases{
        {"empty file", "", "t.bvh:1:1: file is empty; expected HIERARCHY"},
        {"only whitespace", " \r\n\t\n", "t.bvh:1:1: file is empty; expected HIERARCHY"},
        {"binary file", std::string("HIERARCHY\nROOT \0\x01\x02", 17),
         "t.bvh:2: binary data (a NUL byte); expected BVH text"},
        {"not a BVH file", "<html>\n", "t.bvh:1:1: expected HIERARCHY, found '<html>'"},
        {"missing ROOT", replaced(valid, "ROOT Hips", "JOINT Hips"),
         "t.bvh:2:1: expected ROOT, found 'JOINT'"},
        {"missing opening brace", replaced(valid, "ROOT Hips\n{", "ROOT Hips\n"),
         "t.bvh:4:3: expected '{', found 'OFFSET'"},
        {"OFFSET with a word", replaced(valid, "OFFSET 0 10 0", "OFFSET 0 ten 0"),
         "t.bvh:8:14: expected a number (OFFSET y), found 'ten'"},
        {"OFFSET with two values", replaced(valid, "OFFSET 0 10 0", "OFFSET 0 10"),
         "t.bvh:9:5: expected a number (OFFSET z), found 'CHANNELS'"},
        {"too many channels", replaced(valid, "CHANNELS 3", "CHANNELS 7"),
         "t.bvh:9:14: expected a channel count from 0 to 6, found '7'"},
        {"unknown channel name", replaced(valid, "3 Zrotation", "3 Wrotation"),
         "t.bvh:9:16: expected a channel name (Xposition, Yposition, Zposition, Xrotation, Yrotation or "
         "Zrotation), "
         "found 'Wrotation'"},
        {"a channel twice",
         replaced(valid, "Zrotation Xrotation Yrotation\n    End", "Zrotation Zrotation Yrotation\n    End"),
         "t.bvh:9:26: channel Zrotation listed twice for joint 'Spine'"},
        {"duplicate joint name", replaced(valid, "JOINT Spine", "JOINT Hips"),
         "t.bvh:6:9: duplicate joint name 'Hips' (first at line 2)"},
        {"End without Site", replaced(valid, "End Site", "End Point"),
         "t.bvh:10:9: expected Site, found 'Point'"},
        {"unknown keyword in a joint", replaced(valid, "JOINT Spine", "BONE Spine"),
         "t.bvh:6:3: expected JOINT, End Site or '}' in joint 'Hips', found 'BONE'"},
        {"missing closing brace", replaced(valid, "  }\n}\nMOTION", "  }\nMOTION"),
         "t.bvh:15:1: expected JOINT, End Site or '}' in joint 'Hips', found 'MOTION'"},
        {"extra closing brace", replaced(valid, "}\nMOTION", "}\n}\nMOTION"),
         "t.bvh:16:1: expected MOTION, found '}'"},
        {"truncated in the hierarchy", valid.substr(0, valid.find("    End Site")),
         "t.bvh:10:1: unexpected end of file; expected '}' to close joint 'Spine'"},
        {"truncated before MOTION", valid.substr(0, valid.find("MOTION")),
         "t.bvh:16:1: expected MOTION, found end of file"},
        {"missing Frames:", replaced(valid, "Frames: 2", "Count: 2"),
         "t.bvh:17:1: expected Frames:, found 'Count:'"},
        {"frame count not a number", replaced(valid, "Frames: 2", "Frames: two"),
         "t.bvh:17:9: expected a frame count of at least 1, found 'two'"},
        {"negative frame count", replaced(valid, "Frames: 2", "Frames: -2"),
         "t.bvh:17:9: expected a frame count of at least 1, found '-2'"},
        {"fractional frame count", replaced(valid, "Frames: 2", "Frames: 2.5"),
         "t.bvh:17:9: expected a frame count of at least 1, found '2.5'"},
        {"zero frame time", replaced(valid, "0.0333333", "0"),
         "t.bvh:18:13: expected a frame time in seconds from 0.0001 to 60, found '0'"},
        {"negative frame time", replaced(valid, "0.0333333", "-0.03"),
         "t.bvh:18:13: expected a frame time in seconds from 0.0001 to 60, found '-0.03'"},
        {"infinite frame time", replaced(valid, "0.0333333", "inf"),
         "t.bvh:18:13: expected a frame time in seconds from 0.0001 to 60, found 'inf'"},
        {"a joint name that is not UTF-8", replaced(valid, "JOINT Spine", "JOINT Sp\xffine"),
         "t.bvh:6:9: a joint name that is not UTF-8 text"},
        {"a frame time of 1000 s, a day of frames at 30 fps", replaced(valid, "0.0333333", "1000"),
         "t.bvh:18:13: expected a frame time in seconds from 0.0001 to 60, found '1000'"},
        {"more Frames: than the limit", replaced(valid, "Frames: 2", "Frames: 1000001"),
         "t.bvh:17:9: Frames: 1000001 is more than 1000000, the limit on frames (--max-frames raises it)"},
        {"huge Frames: with no data behind it", replaced(valid, "Frames: 2", "Frames: 900000"),
         "t.bvh:17:9: Frames: 900000 frames of 9 values cannot fit in the rest of the file"},
        {"a frame line with too few values", replaced(valid, "1 90 0 10 0 0 5 0 0", "1 90 0 10 0 0 5 0"),
         "t.bvh:20:1: frame 1 has 8 values, expected 9"},
        {"a frame line with too many values", replaced(valid, "0 90 0 0 0 0 0 0 0", "0 90 0 0 0 0 0 0 0 0"),
         "t.bvh:19:1: frame 0 has 10 values, expected 9"},
        {"a non-number in the data", replaced(valid, "1 90 0 10", "1 90 x 10"),
         "t.bvh:20:6: expected a number in frame 1, found 'x'"},
        {"NaN in the data", replaced(valid, "1 90 0 10", "1 90 nan 10"),
         "t.bvh:20:6: expected a number in frame 1, found 'nan'"},
        {"infinity in the data", replaced(valid, "1 90 0 10", "1 90 -inf 10"),
         "t.bvh:20:6: expected a number in frame 1, found '-inf'"},
        {"fewer frame lines than Frames: says",
         replaced(replaced(valid, "Frames: 2", "Frames: 3"), "1 90 0 10 0 0 5 0 0",
                  "1.000 90.000 0.000 10.000 0.000 0.000 5.000 0.000 0.000"),
         "t.bvh:21:1: the data ends after 2 frames; Frames: says 3"},
        {"more frame lines than Frames: says", replaced(valid, "Frames: 2", "Frames: 1"),
         "t.bvh:20:1: more frame lines than Frames: says (1); expected end of file"},
        {"no channels at all",
         "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 0\n}\nMOTION\nFrames: 1\nFrame Time: 1\n",
         "t.bvh:6: the hierarchy has no channels"},
    };
    REQUIRE(cases.size() >= 20);
    for (const auto& c : cases) {
        INFO(c.what);
        try {
            motion::parse_bvh(c.text, "t.bvh");
            FAIL("no error for: " << c.what);
        } catch (const motion::input_error& e) {
            CHECK(std::string(e.what()) == c.message);
            CHECK(e.file() == "t.bvh");
        }
    }
}

TEST_CASE("a file that cannot be opened is an error naming it", "[bvh][errors]") {
    try {
        motion::load_bvh("/nonexistent/walk.bvh");
        FAIL("no error");
    } catch (const motion::input_error& e) {
        CHECK(std::string(e.what()) == "/nonexistent/walk.bvh: cannot open file");
    }
}

TEST_CASE("every kept fuzzing input parses or gets an input_error", "[bvh][errors][fuzz]") {
    int inputs = 0;
    for (const auto& entry : std::filesystem::directory_iterator(MOTION_FUZZ_CORPUS)) {
        INFO(entry.path().string());
        ++inputs;
        try {
            motion::parse_bvh(test_data::read_text(entry.path()), entry.path().filename().string());
        } catch (const motion::input_error&) {
        }
    }
    CHECK(inputs > 0);
}

TEST_CASE("files read on several threads give their clips in order and the first bad file's error",
          "[bvh][errors]") {
    const auto files = test_data::all_bvh_files();
    REQUIRE(files.size() > 8);
    const auto clips = motion::load_bvh_files(files, 3);
    REQUIRE(clips.size() == files.size());
    for (std::size_t n = 0; n < files.size(); ++n) {
        const motion::clip alone = motion::load_bvh(files[n]);
        CHECK(clips[n].source == alone.source);
        CHECK(clips[n].name == alone.name);
        CHECK(clips[n].translations == alone.translations);
        CHECK(std::equal(clips[n].rotations.begin(), clips[n].rotations.end(), alone.rotations.begin(),
                         alone.rotations.end(),
                         [](const auto& x, const auto& y) { return x.coeffs() == y.coeffs(); }));
    }
    // The first bad file is slow to fail (its error is at its end) and the second fails at once:
    // "the first error thrown" would be the second's on two threads.
    const std::string text = test_data::read_text(test_data::file("cmu/01_01.bvh"));
    const int frames = motion::parse_bvh(text, "01_01.bvh").frames;
    const auto lines = std::count(text.begin(), text.end(), '\n');
    REQUIRE(text.ends_with('\n'));
    struct removed_at_exit {
        std::filesystem::path path;
        ~removed_at_exit() { std::filesystem::remove(path); }
    } slow{std::filesystem::temp_directory_path() /
           ("motion_load_files_test_" + std::to_string(getpid()) + ".bvh")};
    std::ofstream(slow.path, std::ios::binary) << text << " 1\n";
    std::vector<std::filesystem::path> bad{slow.path, "/nonexistent/second.bvh"};
    bad.insert(bad.end(), files.begin(), files.begin() + 4);
    for (const int threads : {1, 2, 4}) {
        INFO(threads << " threads");
        try {
            motion::load_bvh_files(bad, threads);
            FAIL("no error");
        } catch (const motion::input_error& e) {
            CHECK(std::string(e.what()) == slow.path.string() + ":" + std::to_string(lines + 1) +
                                               ":2: more frame lines than Frames: says (" +
                                               std::to_string(frames) + "); expected end of file");
        }
    }
}

TEST_CASE("a file whose frames end early never makes the clip's whole storage resident", "[bvh][errors]") {
    // One channel and 2000 end sites: the text bounds the frames by the channels (two bytes a
    // value), while the clip stores every point of every frame: 20 000 frames declared, 2.2 GB.
    std::string text = "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 1 Xrotation\n";
    for (int k = 0; k < 2000; ++k) text += "  End Site\n  {\n    OFFSET 0 1 0\n  }\n";
    text += "}\nMOTION\nFrames: 20000\nFrame Time: 0.0333333\n1\n2\n3\n" + std::string(40'000, ' ');
    const auto peak_kib = [] {
        rusage usage{};
        getrusage(RUSAGE_SELF, &usage);
        return usage.ru_maxrss;
    };
    const long before = peak_kib();
    CHECK_THROWS_WITH(motion::parse_bvh(text, "early.bvh"),
                      Catch::Matchers::EndsWith("the data ends after 3 frames; Frames: says 20000"));
    CHECK(peak_kib() - before < 256 << 10);
}
