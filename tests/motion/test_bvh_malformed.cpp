// Malformed input, table-driven: each case must give a BvhError at the right line and column
// with a message that says what was expected and what was found.
#include <catch2/catch.hpp>

#include <cstring>

#include "strider/motion/bvh.h"

using namespace strider;
using namespace strider::motion;

namespace {

const std::string kBase =
    "HIERARCHY\n"                                                                 // 1
    "ROOT Hips\n"                                                                 // 2
    "{\n"                                                                         // 3
    "\tOFFSET 0 0 0\n"                                                            // 4
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"  // 5
    "\tJOINT Chest\n"                                                             // 6
    "\t{\n"                                                                       // 7
    "\t\tOFFSET 0 10 0\n"                                                         // 8
    "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"                              // 9
    "\t\tEnd Site\n"                                                              // 10
    "\t\t{\n"                                                                     // 11
    "\t\t\tOFFSET 0 5 0\n"                                                        // 12
    "\t\t}\n"                                                                     // 13
    "\t}\n"                                                                       // 14
    "}\n"                                                                         // 15
    "MOTION\n"                                                                    // 16
    "Frames: 2\n"                                                                 // 17
    "Frame Time: 0.0333333\n"                                                     // 18
    "0 90 0 0 0 0 10 20 30\n"                                                     // 19
    "1 90 0 0 0 0 11 21 31\n";                                                    // 20

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = kBase;
  const auto pos = s.find(from);
  REQUIRE(pos != std::string::npos);
  return s.replace(pos, from.size(), to);
}
std::string cut_after(const std::string& marker) {
  const auto pos = kBase.find(marker);
  REQUIRE(pos != std::string::npos);
  return kBase.substr(0, pos + marker.size());
}
std::string deep_nesting(int depth) {
  std::string s = "HIERARCHY\nROOT j\n{\nOFFSET 0 0 0\n";
  for (int i = 0; i < depth; ++i) s += "JOINT j\n{\nOFFSET 0 0 0\n";
  return s;
}

std::string wide_tree(int children) {
  std::string s = "HIERARCHY\nROOT j\n{\nOFFSET 0 0 0\n";
  for (int i = 0; i < children; ++i) s += "JOINT j\n{\nOFFSET 0 0 0\n}\n";
  return s;
}

struct Case {
  const char* name;
  std::string text;
  int line, column;
  const char* message;  // a part of the message
};

}  // namespace

TEST_CASE("the base document of the malformed table is valid", "[bvh][malformed]") {
  const auto doc = parse_bvh(kBase, "base.bvh");
  CHECK(doc.joint_count() == 2);
  CHECK(doc.frame_count == 2);
  CHECK(doc.channel_count == 9);
}

TEST_CASE("malformed BVH gives FILE:LINE:COL errors", "[bvh][malformed]") {
  const Case cases[] = {
      {"empty file", "", 1, 1,
       "expected 'HIERARCHY' at the start of a BVH file, found end of file"},
      {"truncated header", cut_after("\t\tOFFSET 0 10"), 8, 14,
       "expected a number for OFFSET z, found end of file"},
      {"no MOTION", cut_after("}\n}\n"), 16, 1, "expected 'ROOT' or 'MOTION', found end of file"},
      {"truncated motion", cut_after("1 90 0"), 20, 7, "frame 2 has 3 values, expected 9"},
      {"Frames larger than the data", replaced("Frames: 2", "Frames: 5"), 21, 1,
       "the file ends after 2 of the 5 frames that 'Frames:' declares"},
      {"lying Frames count", replaced("Frames: 2", "Frames: 99999999"), 21, 1,
       "ends after 2 of the 99999999 frames"},
      {"absurd Frames count", replaced("Frames: 2", "Frames: 1000000000"), 17, 9,
       "'1000000000' is too large"},
      {"negative Frames", replaced("Frames: 2", "Frames: -3"), 17, 9,
       "expected a non-negative integer for Frames, found '-3'"},
      {"fractional Frames", replaced("Frames: 2", "Frames: 2.5"), 17, 9, "found '2.5'"},
      {"Frames without a colon", replaced("Frames: 2", "Frames 2"), 17, 1,
       "expected 'Frames:', found 'Frames'"},
      {"fewer Frames than rows", replaced("Frames: 2", "Frames: 1"), 20, 1,
       "after the last of 1 frames"},
      {"zero frame time", replaced("0.0333333", "0"), 18, 13,
       "Frame Time must be positive, found '0'"},
      {"negative frame time", replaced("0.0333333", "-0.0333333"), 18, 13,
       "Frame Time must be positive"},
      {"misspelt Frame Time", replaced("Frame Time:", "Frame Tim:"), 18, 7,
       "expected 'Frame Time:', found 'Tim:'"},
      {"row too short", replaced("0 90 0 0 0 0 10 20 30", "0 90 0 0 0 0 10 20"), 19, 19,
       "frame 1 has 8 values, expected 9"},
      {"row too long", replaced("0 90 0 0 0 0 10 20 30", "0 90 0 0 0 0 10 20 30 40"), 19, 23,
       "frame 1 has more than 9 values, found '40'"},
      {"word in motion", replaced("0 0 10 20", "0 0 abc 20"), 19, 14,
       "expected a number in frame 1, found 'abc'"},
      {"number glued to a word", replaced("0 0 10 20", "0 0 10x 20"), 19, 14, "found '10x'"},
      {"NaN in motion", replaced("0 0 10 20", "0 0 nan 20"), 19, 14,
       "expected a finite number in frame 1, found 'nan'"},
      {"Inf in motion", replaced("0 0 10 20", "0 0 -inf 20"), 19, 14,
       "expected a finite number in frame 1, found '-inf'"},
      {"overflowing number", replaced("0 0 10 20", "0 0 1e999 20"), 19, 14,
       "number out of range in frame 1"},
      {"7 channels", replaced("CHANNELS 6", "CHANNELS 7"), 5, 11,
       "the CHANNELS count '7' is too large (limit 6)"},
      {"CHANNELS count not a number", replaced("CHANNELS 6", "CHANNELS six"), 5, 11, "found 'six'"},
      {"fewer channel names than declared",
       replaced("CHANNELS 3 Zrotation Xrotation Yrotation",
                "CHANNELS 4 Zrotation Xrotation Yrotation"),
       10, 3, "CHANNELS 4 lists only 3 channel names, found 'End'"},
      {"more channel names than declared",
       replaced("CHANNELS 3 Zrotation Xrotation", "CHANNELS 2 Zrotation Xrotation"), 9, 34,
       "more channel names than CHANNELS 2 declares, found 'Yrotation'"},
      {"unknown channel name",
       replaced("Zrotation Xrotation Yrotation\n\t\tEnd", "Zrotation Wrotation Yrotation\n\t\tEnd"),
       9, 24, "unknown channel name 'Wrotation'"},
      {"repeated channel name",
       replaced("Zrotation Xrotation Yrotation\n\t\tEnd", "Zrotation Zrotation Yrotation\n\t\tEnd"),
       9, 24, "channel 'Zrotation' repeated in one joint"},
      {"unnamed joint", replaced("JOINT Chest", "JOINT"), 6, 7,
       "expected a joint name after JOINT"},
      {"unnamed root", replaced("ROOT Hips", "ROOT"), 2, 5, "expected a joint name after ROOT"},
      {"short OFFSET", replaced("OFFSET 0 10 0", "OFFSET 0 10"), 9, 3,
       "expected a number for OFFSET z, found 'CHANNELS'"},
      {"missing OFFSET", replaced("\t\tOFFSET 0 10 0\n", ""), 8, 3,
       "expected 'OFFSET', found 'CHANNELS'"},
      {"second OFFSET", replaced("\t\tEnd Site", "\t\tOFFSET 1 1 1\n\t\tEnd Site"), 10, 3,
       "a second OFFSET in one joint"},
      {"End Site with channels",
       replaced("\t\t\tOFFSET 0 5 0\n", "\t\t\tOFFSET 0 5 0\n\t\t\tCHANNELS 1 Xrotation\n"), 13, 4,
       "an End Site cannot have CHANNELS"},
      {"End without Site", replaced("End Site", "End Sight"), 10, 7,
       "expected 'Site' after 'End', found 'Sight'"},
      {"missing closing brace", replaced("\t}\n}\n", "}\n"), 15, 1,
       "MOTION inside a joint block: 1 block(s) not closed"},
      {"extra closing brace", replaced("}\nMOTION", "}\n}\nMOTION"), 16, 1,
       "expected 'ROOT' or 'MOTION', found '}'"},
      {"unknown keyword in a joint", replaced("\t\tEnd Site", "\t\tBONE x"), 10, 3,
       "expected 'JOINT', 'End Site' or '}', found 'BONE'"},
      {"missing opening brace", replaced("\tJOINT Chest\n\t{\n", "\tJOINT Chest\n"), 7, 3,
       "expected '{' to open the joint block, found 'OFFSET'"},
      {"binary garbage", std::string("\x89PNG\r\n\x1a\nIHDR", 12), 1, 1,
       "expected 'HIERARCHY' at the start of a BVH file, found '\\x89PNG'"},
      {"binary with NUL", std::string("HIERARCHY\n\x01\x02\x00\x03", 14), 2, 3,
       "NUL byte: this is binary data or UTF-16 text"},
      {"UTF-16 LE with BOM", std::string("\xff\xfeH\0I\0", 6), 1, 1,
       "the file is UTF-16 text; save it as UTF-8 or ASCII"},
      {"UTF-16 BE with BOM", std::string("\xfe\xff\0H\0I", 6), 1, 1, "UTF-16"},
      {"UTF-16 LE without BOM", std::string("H\0I\0E\0", 6), 1, 2, "NUL byte"},
      {"200,000-deep nesting", deep_nesting(200000), 5 + 3 * 999, 1,
       "joints nested deeper than 1000 levels"},
      {"more than 10,000 joints", wide_tree(20000), 5 + 4 * 9999, 8,
       "more than 10000 joints and End Sites"},
      {"brace in a joint name", replaced("JOINT Chest", "JOINT Chest{{"), 6, 8,
       "joint name 'Chest{' contains a brace"},
      {"frames without any channels",
       "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 100000000\nFrame Time: 1\n", 7, 9,
       "Frames: 100000000 but no joint has CHANNELS"},
      {"NUL after a lone CR", std::string("HIERARCHY\r\0", 11), 2, 1, "NUL byte"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.name);
    try {
      parse_bvh(c.text, "bad.bvh");
      FAIL("parsed without error");
    } catch (const BvhError& e) {
      const std::string what = e.what();
      CAPTURE(what);
      CHECK(e.file() == "bad.bvh");
      CHECK(e.line() == c.line);
      CHECK(e.column() == c.column);
      CHECK_THAT(what, Catch::StartsWith("bad.bvh:" + std::to_string(c.line) + ":" +
                                         std::to_string(c.column) + ": "));
      CHECK_THAT(what, Catch::Contains(c.message));
    }
  }
}

TEST_CASE("arguably valid variants parse correctly", "[bvh][malformed]") {
  const auto base = parse_bvh(kBase, "base");
  auto same_as_base = [&](const std::string& text) {
    const auto doc = parse_bvh(text, "variant");
    REQUIRE(doc.joints.size() == base.joints.size());
    for (std::size_t j = 0; j < doc.joints.size(); ++j) {
      CHECK(doc.joints[j].name == base.joints[j].name);
      CHECK(doc.joints[j].channels == base.joints[j].channels);
    }
    CHECK(doc.frame_count == base.frame_count);
    CHECK(doc.motion == base.motion);
  };
  SECTION("CRLF line ends") {
    std::string crlf;
    for (char c : kBase) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    same_as_base(crlf);
  }
  SECTION("mixed CRLF and LF, like the CMU take") {
    same_as_base(replaced("MOTION\n", "MOTION\r\n"));
  }
  SECTION("keywords in any case") {
    std::string s = kBase;
    for (auto [from, to] : {std::pair{"HIERARCHY", "hierarchy"},
                            {"ROOT", "Root"},
                            {"OFFSET", "offset"},
                            {"CHANNELS", "channels"},
                            {"End Site", "END SITE"},
                            {"MOTION", "Motion"},
                            {"Frames:", "FRAMES:"},
                            {"Frame Time:", "frame time:"}}) {
      for (auto pos = s.find(from); pos != std::string::npos; pos = s.find(from, pos + 1))
        s.replace(pos, std::strlen(from), to);
    }
    same_as_base(s);
  }
  SECTION("no newline after the last row, blank lines and trailing spaces") {
    same_as_base(kBase.substr(0, kBase.size() - 1));
    same_as_base(replaced("0 20 30\n1", "0 20 30  \n\n \n1") + "\n\n   \n");
  }
  SECTION("'Frames :' and 'Frame Time :' with spaces, tabs or nothing after the colon") {
    same_as_base(replaced("Frames: 2\nFrame Time: ", "Frames :\t2\nFrame  Time :\t"));
    same_as_base(replaced("Frames: 2\nFrame Time: ", "Frames:2\nFrame Time:"));
  }
  SECTION("a UTF-8 byte order mark") { same_as_base("\xef\xbb\xbf" + kBase); }
  SECTION("opening brace on the name line") {
    same_as_base(replaced("JOINT Chest\n\t{", "JOINT Chest {"));
  }
  SECTION("number spellings: .5, -.5, +1, 1e-3, 1E2") {
    const auto doc =
        parse_bvh(replaced("0 90 0 0 0 0 10 20 30", ".5 -.5 +1 1e-3 1E2 -0 10 20 30"), "numbers");
    CHECK(doc.frame(0)[0] == 0.5);
    CHECK(doc.frame(0)[1] == -0.5);
    CHECK(doc.frame(0)[2] == 1.0);
    CHECK(doc.frame(0)[3] == 0.001);
    CHECK(doc.frame(0)[4] == 100.0);
  }
  SECTION("zero frames") {
    const auto doc = parse_bvh(
        cut_after("Frame Time: 0.0333333\n").replace(kBase.find("Frames: 2"), 9, "Frames: 0"),
        "zero");
    CHECK(doc.frame_count == 0);
    CHECK(doc.motion.empty());
  }
  SECTION("a joint with CHANNELS 0 and two ROOTs") {
    const auto doc = parse_bvh(
        "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nROOT B\n{\nOFFSET 1 0 0\nCHANNELS 1 "
        "Yrotation\n}\n"
        "MOTION\nFrames: 1\nFrame Time: 1\n45\n",
        "two roots");
    CHECK(doc.joints.size() == 2);
    CHECK(doc.joints[1].parent == -1);
    CHECK(doc.channel_count == 1);
  }
}
