// Headers that claim more points than their file can hold are refused before anything is
// allocated (PCD and PLY), with a message naming the file, the claim and what fits; honest
// files of the same shapes still load.
#include <gtest/gtest.h>

#include <fstream>

#include "loopscope/core/io/CloudIO.hpp"
#include "support/TempDir.hpp"
#include "support/TestData.hpp"

using namespace loopscope;

namespace {

std::string write(const test::TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = dir.file(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string pcdHeader(const std::string& points, const std::string& data) {
  return "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + points +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + points + "\nDATA " + data + "\n";
}
std::string plyHeader(const std::string& format, const std::string& vertices, const std::string& extra = "") {
  return "ply\nformat " + format + " 1.0\n" + extra + "element vertex " + vertices +
         "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
}

void expectRefused(const std::string& path, const std::string& says) {
  auto c = core::loadCloud(path);
  ASSERT_FALSE(c.isOk()) << path;
  EXPECT_NE(c.status().message().find(path), std::string::npos) << c.status().message();
  EXPECT_NE(c.status().message().find(says), std::string::npos) << c.status().message();
}

}  // namespace

TEST(LyingHeader, PlyElementCountsBeyondTheFileAreRefused) {
  test::TempDir dir;
  // 10^9 vertices in 12 bytes of ascii body (the GUI spent 3.5 GB and 20 s on this).
  expectRefused(write(dir, "a.ply", plyHeader("ascii", "1000000000") + "0 0 0\n1 1 1\n"),
                "claims 1000000000 'vertex' elements but the file can hold at most 2");
  // 2^32 and more: PCL's reader asserts (aborts) on these.
  expectRefused(write(dir, "b.ply", plyHeader("binary_little_endian", "4294967296") + std::string(12, 'x')),
                "at most 2147483647");
  expectRefused(write(dir, "c.ply", plyHeader("binary_little_endian", "99999999999") + std::string(12, 'x')),
                "refused before reading");
  // Binary: 12 bytes a vertex, so 24 bytes hold 2, not 3.
  expectRefused(write(dir, "d.ply", plyHeader("binary_little_endian", "3") + std::string(24, '\0')),
                "can hold at most 2");
  // A range grid without a range_grid element must have one cell per vertex.
  expectRefused(
      write(dir, "e.ply", plyHeader("ascii", "2", "obj_info num_cols 512\nobj_info num_rows 400\n") + "0 0 0\n1 1 1\n"),
      "differs from the 2 vertices");
  // The honest versions load.
  auto ok = core::loadCloud(write(dir, "ok.ply", plyHeader("ascii", "2") + "0 0 0\n1 1 1"));
  ASSERT_TRUE(ok.isOk()) << ok.status().message();
  EXPECT_EQ(ok->size(), 2u);
  auto okBinary =
      core::loadCloud(write(dir, "okb.ply", plyHeader("binary_little_endian", "2") + std::string(24, '\0')));
  ASSERT_TRUE(okBinary.isOk()) << okBinary.status().message();
  EXPECT_EQ(okBinary->size(), 2u);
}

TEST(LyingHeader, PcdPointCountsBeyondTheFileAreRefused) {
  test::TempDir dir;
  expectRefused(write(dir, "a.pcd", pcdHeader("100000000", "ascii") + "0 0 0\n"),
                "claims 100000000 points but the file can hold at most 1");
  expectRefused(write(dir, "b.pcd", pcdHeader("4294967296", "binary") + std::string(12, '\0')), "at most 2147483647");
  // binary_compressed: 4 GB uncompressed from a few bytes is more than LZF can expand.
  std::string compressed = pcdHeader("357913941", "binary_compressed");
  const std::uint32_t sizes[2] = {8, 357913941u * 12u};
  compressed.append(reinterpret_cast<const char*>(sizes), sizeof(sizes));
  compressed.append(8, 'x');
  expectRefused(write(dir, "c.pcd", compressed), "uncompressed bytes");
  // WIDTH x HEIGHT overflowing 64 bits is not POINTS.
  expectRefused(write(dir, "d.pcd",
                      "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 999999999999\nHEIGHT "
                      "999999999999\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n0 0 0\n"),
                "WIDTH x HEIGHT differs from POINTS");
  // The last value needs no newline.
  auto ok = core::loadCloud(write(dir, "ok.pcd", pcdHeader("3", "ascii") + "0 0 0\n1 0 0\n0 1 0"));
  ASSERT_TRUE(ok.isOk()) << ok.status().message();
  EXPECT_EQ(ok->size(), 3u);
}

TEST(LyingHeader, AsciiPcdValuesThatAreNotNumbersOrAreMissingAreRefused) {
  test::TempDir dir;
  // PCL reads both as 0: a point at the origin that nobody measured.
  expectRefused(write(dir, "abc.pcd", pcdHeader("2", "ascii") + "0 0 0\nabc 1 1\n"), "'abc' is not a number");
  expectRefused(write(dir, "short.pcd", pcdHeader("2", "ascii") + "0.000 0.000 0.000\n1.000 1.000\n"),
                "has 2 values, the header says 3");
  expectRefused(write(dir, "few.pcd", pcdHeader("3", "ascii") + "0.000 0.000 0.000\n1.000 1.000 1.000\n"),
                "2 data lines");
  // nan is what PCL writes for a missing value, and CRLF line ends are text too.
  auto ok = core::loadCloud(write(dir, "nan.pcd", pcdHeader("2", "ascii") + "nan nan nan\r\n1 1 1\r\n"));
  ASSERT_TRUE(ok.isOk()) << ok.status().message();
  EXPECT_EQ(ok->size(), 1u);
}

TEST(LyingHeader, PlyColoursOutOfOrderAreRefusedInsteadOfFailingPclsAssertion) {
  test::TempDir dir;
  const auto ply = [](const std::string& colours) {
    return "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n" + colours +
           "end_header\n0 0 0" + std::string(colours.empty() ? "" : " 1 2 3") + "\n";
  };
  // Found by fuzz_cloud: a lone 'blue' ended the process in PCL's reader (ply_io.cpp:401).
  expectRefused(write(dir, "blue.ply", ply("property uchar blue\nproperty uchar x1\nproperty uchar x2\n")),
                "vertex colours must be uchar red, green, blue");
  expectRefused(write(dir, "bgr.ply", ply("property uchar blue\nproperty uchar green\nproperty uchar red\n")),
                "the file has: blue green red");
  // PCL names a property by the word after its type: "gree x red" is a property "gree", not "red".
  expectRefused(write(dir, "extra.ply", ply("property uchar gree x red\nproperty uchar green\nproperty uchar blue\n")),
                "bad property line");
  // Found by the asan stage's mutated inputs: PCL skips "end_header78" (an unknown keyword) and
  // reads on, so the lone 'blue' after it reached the assertion; the header ends where PCL's does.
  expectRefused(write(dir, "late.ply",
                      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                      "property float z\nend_header78\nproperty uchar blue\nend_header\n0 0 0 1\n"),
                "the file has: blue");
  auto ok =
      core::loadCloud(write(dir, "rgb.ply", ply("property uchar red\nproperty uchar green\nproperty uchar blue\n")));
  ASSERT_TRUE(ok.isOk()) << ok.status().message();
  EXPECT_TRUE(ok->hasColor());
  auto diffuse = core::loadCloud(write(
      dir, "d.ply", ply("property uchar diffuse_red\nproperty uchar diffuse_green\nproperty uchar diffuse_blue\n")));
  EXPECT_TRUE(diffuse.isOk()) << diffuse.status().message();
}

TEST(LyingHeader, AFieldSmallerThanItIsReadAsIsRefused) {
  // Found by fuzz_cloud (ASan: heap-buffer-overflow): "rgb" declared 2 bytes was read as 4, past
  // the end of the last point.
  test::TempDir dir;
  std::string pcd =
      "VERSION .7\nFIELDS x y z rgb\nSIZE 4 4 4 2\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA binary\n";
  pcd.append(2 * 14, '\x01');
  expectRefused(write(dir, "rgb2.pcd", pcd), "field 'rgb' must be 4 bytes");
}

TEST(LyingHeader, FloatsOfOneOrTwoBytesAreRefusedAndEightByteOnesLoad) {
  // Found by fuzz_cloud (SIGSEGV in PCL's reader): "SIZE 2" with "TYPE F" maps to no PCL type,
  // and the reader then copied through a null pointer.
  test::TempDir dir;
  for (const std::string size : {"1", "2"}) {
    std::string pcd = "VERSION .7\nFIELDS x y z\nSIZE " + size + " 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\n" +
                      "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA binary\n";
    pcd.append(3 * (8 + std::stoul(size)), '\x01');
    expectRefused(write(dir, "f" + size + ".pcd", pcd), "is TYPE F with SIZE " + size + " (floats are 4 or 8 bytes)");
  }
  std::string pcd =
      "VERSION .7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA binary\n";
  for (double v : {1.0, 2.0, 3.0, -1.0, -2.0, -3.0}) pcd.append(reinterpret_cast<const char*>(&v), sizeof v);
  auto c = core::loadCloud(write(dir, "f8.pcd", pcd));
  ASSERT_TRUE(c.isOk()) << c.status().message();
  ASSERT_EQ(c.value().points.size(), 2u);
  EXPECT_FLOAT_EQ(c.value().points[1].z(), -3.0f);
}

TEST(LyingHeader, CoordinatesWhoseSquaresOverflowFloatAreRefusedInEveryFormat) {
  // Found by fuzz_cloud (a timeout): a PLY whose coordinates reach 2e35 m loaded, and the
  // resolution estimate's kd-tree, unable to compare infinite squared distances, visited every
  // point for every query.
  test::TempDir dir;
  const std::string says = "beyond the 1e+18 m at which distances overflow single precision";
  expectRefused(write(dir, "big.xyz", "1 2 3\n1e30 0 0\n4 5 6\n"), says);
  expectRefused(write(dir, "big.ply", plyHeader("ascii", "3") + "1 2 3\n0 -2e35 0\n4 5 6\n"), says);
  expectRefused(write(dir, "big.pcd", pcdHeader("3", "ascii") + "1 2 3\n0 0 3e19\n4 5 6\n"), says);
  // Large but representable: loads (with its precision warning elsewhere).
  auto c = core::loadCloud(write(dir, "ok.xyz", "1 2 3\n1e17 0 0\n4 5 6\n"));
  ASSERT_TRUE(c.isOk()) << c.status().message();
  EXPECT_EQ(c.value().points.size(), 3u);
}

TEST(LyingHeader, BinaryDataThatBeginsLikeAHeaderLineIsRefused) {
  // Found by fuzz_cloud: PCL parses the first line after DATA as a header line; data beginning
  // with "COLUMNS" or "FIELDS" corrupted its field list and crashed the process (SIGSEGV).
  test::TempDir dir;
  // Found later: PCL skips "VERSION" and "#" lines there too, and parses the line after them
  // (a whole second header, in the fuzzer's input: an allocation of 100 TB).
  for (const std::string start : {"COLUMNS", "\n\tFIELDS", "VERSION\nWIDTH 9", "#\n\nVERSIONx\n POINTS 7"}) {
    std::string pcd = pcdHeader("4", "binary") + start;
    pcd.resize(pcdHeader("4", "binary").size() + 4 * 12, 'A');
    expectRefused(write(dir, "h.pcd", pcd), "which PCL's reader would take for a header line");
  }
}

TEST(LyingHeader, BinaryDataThatMerelyBeginsWithAHashOrVersionBytesStillLoads) {
  // PCL skips such a line and stops at the next one that is not a header key: harmless.
  test::TempDir dir;
  const std::string header = pcdHeader("4", "binary");
  for (const std::string start : {"#", "VERSION", "#x\n\x01\x02"}) {
    std::string pcd = header + start;
    pcd.resize(header.size() + 4 * 12, '\x01');
    auto c = core::loadCloud(write(dir, "ok.pcd", pcd));
    ASSERT_TRUE(c.isOk()) << c.status().message();
    EXPECT_EQ(c.value().points.size(), 4u);
  }
}

TEST(LyingHeader, TheStanfordRangeScansWithTheirGridStillLoad) {
  LOOPSCOPE_REQUIRE_REAL_DATA();
  auto c = core::loadCloud(test::realData("stanford_bunny_raw/bun000.ply"));
  ASSERT_TRUE(c.isOk()) << c.status().message();
  EXPECT_EQ(c->size(), 40256u);
}
