#include "io/FileSanity.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <vector>

namespace loopscope::core {
namespace {

Status bad(const std::string& path, const std::string& what) {
  return makeError(ErrorCode::InvalidInput, path + ": corrupt pcd file (" + what + ")");
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream ss(line);
  std::vector<std::string> out;
  for (std::string w; ss >> w;) out.push_back(w);
  return out;
}

/// Printable excerpt of untrusted text for an error message.
std::string printable(const std::string& s) {
  std::string out;
  for (char c : s.substr(0, 24)) out.push_back(c >= 0x20 && c < 0x7f ? c : '?');
  return out;
}

/// a * b, or false when it does not fit in 64 bits.
bool mul(std::uint64_t a, std::uint64_t b, std::uint64_t& out) {
  return !__builtin_mul_overflow(a, b, &out);
}

Status tooMany(const std::string& path, const std::string& format, std::uint64_t claimed, const std::string& what,
               std::uint64_t fits) {
  return makeError(ErrorCode::InvalidInput,
                   path + ": corrupt " + format + " file (the header claims " + std::to_string(claimed) + " " + what +
                       " but the file can hold at most " + std::to_string(fits) + "; refused before reading)");
}

bool toUnsigned(const std::string& s, std::uint64_t& out) {
  if (s.empty() || s.size() > 12) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  out = std::stoull(s);
  return true;
}

}  // namespace

namespace {

/// PCL 1.13's header loop does not stop at DATA: it goes on reading lines, skipping empty ones,
/// comments (`#...`) and `VERSION...`, and parses any line whose first word begins with a
/// header key, until the first other line. So binary data that begins with such lines (found by
/// fuzz_cloud: `FIELDS`, `COLUMNS`, and `VERSION` followed by a whole second header) rewrites the
/// header PCL reads the data with. Returns the first word of the first line after DATA that PCL
/// would take for a header line, or "" when it would stop; the stream is left where it was.
/// The PCD header keys PCL parses (VERSION aside, which it skips).
constexpr const char* kPcdKeys[] = {"FIELDS", "COLUMNS", "SIZE",      "TYPE",   "COUNT",
                                    "WIDTH",  "HEIGHT",  "VIEWPOINT", "POINTS", "DATA"};

std::string headerLikeDataLine(std::istream& in) {
  const auto start = in.tellg();
  std::string found, line;
  // PCL's loop is as long as the skipped lines; past this many the data is not data.
  for (int n = 0; n < 4096 && std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::istringstream ss(line);
    std::string word;
    ss >> word;  // PCL trims, then takes the first whitespace-separated word
    if (word.empty()) break;
    if (word[0] == '#' || word.rfind("VERSION", 0) == 0) continue;
    for (const char* key : kPcdKeys) {
      if (word.rfind(key, 0) == 0) found = word;
    }
    break;
  }
  in.clear();
  in.seekg(start);
  return found;
}

/// PCL reads an ASCII value it cannot parse, or a missing column, as 0: a point at the origin
/// nobody measured. Each line must hold `values` numbers, and there must be `points` lines.
Status checkPcdAsciiBody(const std::string& path, std::istream& in, std::uint64_t values, std::uint64_t points) {
  std::string line;
  std::uint64_t rows = 0, lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto w = words(line);
    if (w.empty()) continue;
    if (++rows > points)
      return bad(path, "more data lines than POINTS (" + std::to_string(points) + ") at line " +
                           std::to_string(lineNo) + " of the data");
    if (w.size() != values)
      return bad(path, "data line " + std::to_string(lineNo) + " has " + std::to_string(w.size()) +
                           " values, the header says " + std::to_string(values));
    for (const auto& token : w) {
      char* end = nullptr;
      (void)std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0')
        return bad(path, "data line " + std::to_string(lineNo) + ": '" + printable(token) + "' is not a number");
    }
  }
  if (rows < points)
    return bad(path,
               "truncated: " + std::to_string(rows) + " data lines, the header says POINTS " + std::to_string(points));
  return Status::ok();
}

}  // namespace

Status checkCoordinateMagnitude(const std::string& path, double maxAbs) {
  if (!(maxAbs > kMaxCoordinateM)) return Status::ok();
  std::ostringstream os;
  os << path << ": a coordinate reaches " << std::setprecision(3) << maxAbs << " m, beyond the " << kMaxCoordinateM
     << " m at which distances overflow single precision; such values are not "
     << "measurements: mark those points NaN or remove them";
  return makeError(ErrorCode::InvalidInput, os.str());
}

Status checkPcdFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(ErrorCode::IoError, path + ": cannot be opened for reading");
  std::map<std::string, std::vector<std::string>> header;
  std::string line;
  std::uint64_t headerBytes = 0;
  bool sawData = false;
  for (int lineNo = 0; lineNo < 64 && std::getline(in, line); ++lineNo) {
    headerBytes += line.size() + 1;
    if (line.empty() || line[0] == '#') continue;
    auto w = words(line);
    if (w.empty()) continue;
    const std::string key = w[0];
    bool known = key == "VERSION";
    for (const char* k : kPcdKeys) known = known || key == k;
    // PCL 1.13's header parser crashes on unknown keys, so they are rejected here.
    if (!known) return bad(path, "unknown header line '" + printable(key) + "'");
    w.erase(w.begin());
    header[key] = w;
    if (key == "DATA") {
      sawData = true;
      break;
    }
  }
  if (!sawData) return bad(path, "no DATA line in the header; is this a PCD file?");
  if (const std::string word = headerLikeDataLine(in); !word.empty()) {
    return bad(path, "the data section holds a line beginning with '" + printable(word.substr(0, 32)) +
                         "', which PCL's reader would take for a header line");
  }
  for (const char* key : {"FIELDS", "SIZE", "TYPE", "WIDTH", "HEIGHT", "POINTS"}) {
    if (!header.count(key) || header[key].empty()) return bad(path, std::string("header has no ") + key);
  }
  const auto& fields = header["FIELDS"];
  const std::size_t nf = fields.size();
  std::vector<std::string> counts = header.count("COUNT") ? header["COUNT"] : std::vector<std::string>(nf, "1");
  if (header["SIZE"].size() != nf || header["TYPE"].size() != nf || counts.size() != nf) {
    return bad(path, "FIELDS, SIZE, TYPE and COUNT have different lengths");
  }
  std::uint64_t pointBytes = 0;
  for (std::size_t i = 0; i < nf; ++i) {
    std::uint64_t size = 0, count = 0;
    const std::string& type = header["TYPE"][i];
    if (!toUnsigned(header["SIZE"][i], size) || !(size == 1 || size == 2 || size == 4 || size == 8)) {
      return bad(path, "field '" + fields[i] + "' has an invalid SIZE");
    }
    if (!(type == "F" || type == "U" || type == "I")) return bad(path, "field '" + fields[i] + "' has an invalid TYPE");
    // PCL has no 1- or 2-byte floats: it maps them to no type and then reads through a null
    // pointer (found by fuzz_cloud).
    if (type == "F" && size != 4 && size != 8) {
      return bad(
          path, "field '" + fields[i] + "' is TYPE F with SIZE " + std::to_string(size) + " (floats are 4 or 8 bytes)");
    }
    if (!toUnsigned(counts[i], count) || count == 0 || count > 100000) {
      return bad(path, "field '" + fields[i] + "' has an invalid COUNT");
    }
    pointBytes += size * count;
  }
  std::uint64_t width = 0, height = 0, points = 0;
  if (!toUnsigned(header["WIDTH"][0], width) || !toUnsigned(header["HEIGHT"][0], height) ||
      !toUnsigned(header["POINTS"][0], points)) {
    return bad(path, "WIDTH, HEIGHT or POINTS is not a number");
  }
  std::uint64_t cells = 0, dataBytes = 0;
  if (!mul(width, height, cells) || cells != points) return bad(path, "WIDTH x HEIGHT differs from POINTS");
  if (points > kMaxCloudPoints) return tooMany(path, "pcd", points, "points", kMaxCloudPoints);
  if (!mul(points, pointBytes, dataBytes)) return bad(path, "POINTS x point size overflows");
  const std::string mode = header["DATA"].empty() ? "" : header["DATA"][0];
  const std::uint64_t fileBytes = std::filesystem::file_size(path);
  const std::uint64_t body = fileBytes > headerBytes ? fileBytes - headerBytes : 0;
  if (mode == "ascii") {
    // Every value is at least one character and a separator.
    std::uint64_t valuesPerPoint = 0;
    for (const auto& c : counts) valuesPerPoint += std::stoull(c);
    // (+1: the last value needs no separator)
    const std::uint64_t fits = (body + 1) / std::max<std::uint64_t>(1, 2 * valuesPerPoint);
    if (points > fits) return tooMany(path, "pcd", points, "points", fits);
    return checkPcdAsciiBody(path, in, valuesPerPoint, points);
  }
  if (mode == "binary") {
    if (fileBytes < headerBytes + dataBytes) {
      return makeError(ErrorCode::InvalidInput, path + ": truncated pcd file (data section holds " +
                                                    std::to_string(fileBytes - headerBytes) + " of " +
                                                    std::to_string(dataBytes) + " bytes)");
    }
    return Status::ok();
  }
  if (mode == "binary_compressed") {
    std::uint32_t sizes[2] = {0, 0};
    in.read(reinterpret_cast<char*>(sizes), sizeof(sizes));
    if (!in || fileBytes < headerBytes + 8 + sizes[0]) {
      return makeError(ErrorCode::InvalidInput, path + ": truncated pcd file (compressed data is cut short)");
    }
    if (sizes[1] != dataBytes) return bad(path, "uncompressed size differs from the header");
    // LZF cannot expand its input more than about 100 times (a back-reference of at most
    // 264 bytes costs 3 bytes), so a larger claim is a lie that would cost memory to find out.
    std::uint64_t most = 0;
    if (!mul(static_cast<std::uint64_t>(sizes[0]) + 16, 128, most) || sizes[1] > most)
      return tooMany(path, "pcd", sizes[1], "uncompressed bytes", most);
    return Status::ok();
  }
  return bad(path, "DATA must be ascii, binary or binary_compressed");
}

namespace {
/// Bytes of a PLY scalar type, 0 when unknown.
std::uint64_t plyTypeBytes(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}
}  // namespace

namespace {

/// PCL 1.13 reads 8-bit vertex colours only as red, green, blue (then alpha) in a row, named
/// with or without "diffuse_"; any other order or a partial set fails an assertion in its
/// reader (ply_io.cpp, vertexColorCallback), which ends the process.
Status checkPlyColours(const std::string& path, const std::vector<std::pair<std::string, std::string>>& props) {
  std::vector<std::size_t> at;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < props.size(); ++i) {
    const auto& [type, name] = props[i];
    const bool byte = type == "uchar" || type == "uint8";
    std::string base = name.rfind("diffuse_", 0) == 0 ? name.substr(8) : name;
    if (byte && (base == "red" || base == "green" || base == "blue" || base == "alpha")) {
      at.push_back(i);
      names.push_back(name);
    }
  }
  if (names.empty()) return Status::ok();
  const std::string p = names[0].rfind("diffuse_", 0) == 0 ? "diffuse_" : "";
  const std::vector<std::string> rgb{p + "red", p + "green", p + "blue"};
  std::vector<std::string> rgba = rgb;
  rgba.push_back(p + "alpha");
  bool consecutive = true;
  for (std::size_t k = 1; k < at.size(); ++k) consecutive = consecutive && at[k] == at[k - 1] + 1;
  if (!consecutive || (names != rgb && names != rgba)) {
    std::string seen;
    for (const auto& n : names) seen += (seen.empty() ? "" : " ") + printable(n);
    return makeError(ErrorCode::InvalidInput,
                     path +
                         ": corrupt ply file (vertex colours must be uchar red, green, blue [alpha] in a row; the "
                         "file has: " +
                         seen + ")");
  }
  return Status::ok();
}

}  // namespace

Status checkPlyFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(ErrorCode::IoError, path + ": cannot be opened for reading");
  std::string line;
  std::getline(in, line);
  if (line.rfind("ply", 0) != 0)
    return makeError(ErrorCode::InvalidInput, path + ": corrupt ply file (no 'ply' magic)");
  std::uint64_t headerBytes = line.size() + 1;
  auto corrupt = [&](const std::string& what) {
    return makeError(ErrorCode::InvalidInput, path + ": corrupt ply file (" + what + ")");
  };
  bool format = false, ascii = false;
  std::uint64_t number = 0, cols = 0, rows = 0, vertices = 0;
  bool haveCols = false, haveRows = false;
  // Elements in order: count and the fewest bytes one can take (binary: its scalar properties
  // plus each list's count; ascii: two characters per property).
  struct Element {
    std::string name;
    std::uint64_t count = 0, minBytes = 0;
    std::vector<std::pair<std::string, std::string>> properties;  // (type, name); lists: ("list", name)
  };
  std::vector<Element> elements;
  for (int lineNo = 0; lineNo < 2000 && std::getline(in, line); ++lineNo) {
    headerBytes += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto w = words(line);
    if (line.rfind("format ", 0) == 0) {
      format = true;
      ascii = w.size() >= 2 && w[1] == "ascii";
    }
    // PCL 1.13's PLY reader aborts the process on a non-numeric element count or range-grid
    // size, and asserts on counts of 2^32 or more, so those are checked here.
    const bool gridSize = w.size() >= 2 && w[0] == "obj_info" && (w[1] == "num_cols" || w[1] == "num_rows");
    if (gridSize) {
      if (w.size() != 3 || !toUnsigned(w[2], number)) return corrupt("bad " + w[1]);
      (w[1] == "num_cols" ? cols : rows) = number;
      (w[1] == "num_cols" ? haveCols : haveRows) = true;
    }
    if (!w.empty() && w[0] == "element") {
      if (w.size() != 3 || !toUnsigned(w[2], number)) return corrupt("bad element line");
      if (number > kMaxCloudPoints)
        return tooMany(path, "ply", number, "'" + printable(w[1]) + "' elements", kMaxCloudPoints);
      elements.push_back({w[1], number, 0, {}});
      if (w[1] == "vertex") vertices = number;
    }
    if (!w.empty() && w[0] == "property" && !elements.empty()) {
      // "property TYPE NAME" or "property list COUNT_TYPE ITEM_TYPE NAME"
      const bool list = w.size() >= 2 && w[1] == "list";
      // Exactly those words: PCL takes the word after the type as the name and ignores the rest,
      // so a line with more would be read as another property than it says (found by fuzz_cloud).
      if (w.size() != (list ? 5u : 3u)) return corrupt("bad property line '" + printable(line) + "'");
      const std::uint64_t bytes = plyTypeBytes(list ? w[2] : w[1]);
      elements.back().minBytes += ascii ? 2 : bytes;
      elements.back().properties.emplace_back(list ? "list" : w[1], list ? w[4] : w[2]);
    }
    // The header ends where PCL's does: at a line whose first word is end_header. PCL skips a
    // line like "end_header78" as an unknown keyword and reads the properties after it (found by
    // the asan stage's mutated inputs: a lone 'blue' after such a line hit PCL's assertion again).
    if (!w.empty() && w[0] == "end_header") {
      if (!format) return corrupt("no format line");
      const std::uint64_t fileBytes = std::filesystem::file_size(path);
      // (ascii: +1, the last value needs no separator)
      const std::uint64_t body = (fileBytes > headerBytes ? fileBytes - headerBytes : 0) + (ascii ? 1 : 0);
      std::uint64_t need = 0;
      for (const auto& e : elements) {
        std::uint64_t bytes = 0;
        if (!mul(e.count, e.minBytes, bytes) || (need += bytes) < bytes || need > body) {
          const std::uint64_t fits = e.minBytes > 0 ? body / e.minBytes : 0;
          return tooMany(path, "ply", e.count, "'" + printable(e.name) + "' elements", fits);
        }
      }
      for (const auto& e : elements) {
        if (e.name != "vertex") continue;
        if (Status st = checkPlyColours(path, e.properties); !st) return st;
      }
      // A range scan's grid (obj_info num_cols / num_rows) places the vertices through its
      // range_grid element (the Stanford scans); without one it must have exactly one cell per
      // vertex, or PCL invents the missing points at the origin.
      bool rangeGrid = false;
      for (const auto& e : elements) rangeGrid = rangeGrid || e.name == "range_grid";
      if (haveCols && haveRows && !rangeGrid) {
        std::uint64_t grid = 0;
        if (!mul(cols, rows, grid) || grid != vertices)
          return corrupt("obj_info num_cols x num_rows (" + std::to_string(cols) + " x " + std::to_string(rows) +
                         ") differs from the " + std::to_string(vertices) + " vertices");
      }
      return Status::ok();
    }
  }
  return makeError(ErrorCode::InvalidInput, path + ": corrupt ply file (no end_header)");
}

}  // namespace loopscope::core
