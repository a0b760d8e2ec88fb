#include "io/AsciiCloud.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string_view>
#include <vector>

#include "io/FileSanity.hpp"
#include "io/TextNumbers.hpp"
#include "loopscope/core/base/AtomicFile.hpp"

namespace loopscope::core {
namespace fs = std::filesystem;

namespace {

enum Role { kSkip = -1, kX, kY, kZ, kR, kG, kB, kNx, kNy, kNz, kIntensity, kRoles };
const std::array<const char*, kRoles> kRoleNames = {"x", "y", "z", "r", "g", "b", "nx", "ny", "nz", "intensity"};

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out;
}

Role roleOf(std::string name) {
  name = lower(name);
  while (!name.empty() && (name.front() == '/' || name.front() == '"' || name.front() == ' ')) name.erase(0, 1);
  while (!name.empty() && (name.back() == '"' || name.back() == ' ')) name.pop_back();
  if (name == "x" || name == "easting" || name == "e") return kX;
  if (name == "y" || name == "northing" || name == "n") return kY;
  if (name == "z" || name == "depth_z" || name == "elevation" || name == "height") return kZ;
  if (name == "r" || name == "red") return kR;
  if (name == "g" || name == "green") return kG;
  if (name == "b" || name == "blue") return kB;
  if (name == "nx" || name == "normal_x") return kNx;
  if (name == "ny" || name == "normal_y") return kNy;
  if (name == "nz" || name == "normal_z") return kNz;
  if (name == "i" || name == "intensity" || name == "scalar_intensity" || name == "reflectance") return kIntensity;
  return kSkip;
}

/// The delimiter of a line: ',' or ';' when present, else white space (0).
char delimiterOf(std::string_view line) {
  if (line.find(',') != std::string_view::npos) return ',';
  if (line.find(';') != std::string_view::npos) return ';';
  return 0;
}

/// Splits one line into fields. With a delimiter, fields are trimmed and empty ones kept (a
/// missing value is an error, not a shift of the columns); without, runs of blanks separate.
void splitLine(std::string_view line, char delim, std::vector<std::string_view>& fields) {
  fields.clear();
  auto trim = [](std::string_view f) {
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
    while (!f.empty() && (f.back() == ' ' || f.back() == '\t' || f.back() == '\r')) f.remove_suffix(1);
    return f;
  };
  if (delim) {
    std::size_t start = 0;
    for (;;) {
      const std::size_t at = line.find(delim, start);
      fields.push_back(trim(line.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start)));
      if (at == std::string_view::npos) break;
      start = at + 1;
    }
    return;
  }
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t b = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > b) fields.push_back(line.substr(b, i - b));
  }
}

bool allNumbers(const std::vector<std::string_view>& fields) {
  for (auto f : fields) {
    double v;
    if (!text_numbers::parseDouble(f.data(), f.data() + f.size(), v)) return false;
  }
  return !fields.empty();
}

Status at(const std::string& path, std::size_t line, const std::string& what) {
  return makeError(ErrorCode::InvalidInput, path + ":" + std::to_string(line) + ": " + what);
}

std::string describe(const std::vector<Role>& roles) {
  std::string s;
  for (Role r : roles) s += (s.empty() ? "" : ",") + std::string(r == kSkip ? "skip" : kRoleNames[r]);
  return s;
}

/// Roles for a file with neither header nor --columns, from the column count and (for 6
/// columns) the values of the first lines.
Result<std::vector<Role>> guessRoles(std::size_t n, const std::vector<std::vector<double>>& firstRows,
                                     const std::string& path) {
  if (n == 3) return std::vector<Role>{kX, kY, kZ};
  if (n == 4) return std::vector<Role>{kX, kY, kZ, kIntensity};
  if (n == 7) return std::vector<Role>{kX, kY, kZ, kIntensity, kR, kG, kB};
  if (n == 6) {
    bool rgb = true, unit = true;
    for (const auto& row : firstRows) {
      for (int k = 3; k < 6; ++k) rgb = rgb && row[k] >= 0.0 && row[k] <= 255.0 && row[k] == std::floor(row[k]);
      unit = unit && std::abs(std::sqrt(row[3] * row[3] + row[4] * row[4] + row[5] * row[5]) - 1.0) < 1e-2;
    }
    if (rgb && !unit) return std::vector<Role>{kX, kY, kZ, kR, kG, kB};
    if (unit && !rgb) return std::vector<Role>{kX, kY, kZ, kNx, kNy, kNz};
  }
  return makeError(ErrorCode::InvalidInput,
                   path + ": " + std::to_string(n) +
                       " columns and no header line: say which is which with --columns (e.g. x,y,z,r,g,b; 'skip' "
                       "for columns to ignore)");
}

}  // namespace

bool isAsciiCloudPath(const std::string& path) {
  const std::string ext = lower(fs::path(path).extension().string());
  return ext == ".xyz" || ext == ".txt" || ext == ".csv" || ext == ".asc" || ext == ".pts" || ext == ".xyzrgb" ||
         ext == ".xyzn";
}

Result<Cloud> readAsciiCloud(const std::string& path, const std::string& columns, const Eigen::Vector3d& offset,
                             AsciiCloudInfo* info) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return makeError(ErrorCode::NotFound, path + ": file not found");
  if (!fs::is_regular_file(path, ec)) return makeError(ErrorCode::InvalidInput, path + ": not a regular file");
  auto text = readWholeFile(path);
  if (!text) return text.status();
  const std::string_view body(*text);
  if (body.find('\0') != std::string_view::npos)
    return makeError(ErrorCode::InvalidInput, path + ": has NUL bytes; an ASCII point file is text");

  std::vector<Role> roles;
  if (!columns.empty()) {
    std::vector<std::string_view> names;
    splitLine(columns, delimiterOf(columns), names);
    for (auto n : names) {
      const std::string name = lower(n);
      const Role r = name == "skip" || name == "_" || name == "-" ? kSkip : roleOf(name);
      if (r == kSkip && !(name == "skip" || name == "_" || name == "-"))
        return makeError(ErrorCode::InvalidInput, "--columns '" + columns + "': '" + name +
                                                      "' is not x, y, z, r, g, b, nx, ny, nz, intensity or skip");
      roles.push_back(r);
    }
  }
  const bool pts = lower(fs::path(path).extension().string()) == ".pts";

  // Pass 1: the lines that count (no blanks, no # comments), the header if any.
  struct Line {
    std::string_view text;
    std::size_t number;
  };
  std::vector<Line> lines;
  std::vector<std::string_view> fields;
  char delim = 0;
  bool decided = false;  // header / count line looked at
  for (std::size_t pos = 0, lineNo = 1; pos < body.size(); ++lineNo) {
    std::size_t eol = body.find('\n', pos);
    if (eol == std::string_view::npos) eol = body.size();
    std::string_view line = body.substr(pos, eol - pos);
    pos = eol + 1;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string_view::npos) continue;
    line.remove_prefix(first);
    if (line[0] == '#') continue;
    if (!decided) {
      decided = true;
      delim = delimiterOf(line);
      splitLine(line, delim, fields);
      const bool slashHeader = line.size() > 2 && line[0] == '/' && line[1] == '/';
      if (slashHeader || !allNumbers(fields)) {
        if (roles.empty())
          for (auto f : fields) roles.push_back(roleOf(std::string(f)));
        continue;
      }
      if (pts && fields.size() == 1) continue;  // the .pts point count
    }
    lines.push_back({line, lineNo});
  }
  if (lines.empty()) return makeError(ErrorCode::Empty, path + ": holds no points");

  auto parseRow = [&](const Line& l, std::vector<double>& v, const std::vector<Role>* named) -> Status {
    splitLine(l.text, delim, fields);
    if (named && fields.size() != named->size()) {
      return at(path, l.number,
                "has " + std::to_string(fields.size()) + " values, expected " + std::to_string(named->size()) + " (" +
                    describe(*named) + ")");
    }
    v.resize(fields.size());
    for (std::size_t c = 0; c < fields.size(); ++c) {
      if (named && (*named)[c] == kSkip) continue;
      if (!text_numbers::parseDouble(fields[c].data(), fields[c].data() + fields[c].size(), v[c])) {
        const std::string name = named ? std::string(" (") + kRoleNames[(*named)[c]] + ")" : "";
        return at(path, l.number,
                  "column " + std::to_string(c + 1) + name + ": '" + std::string(fields[c]) + "' is not a number");
      }
    }
    return Status::ok();
  };
  std::vector<double> v;
  if (roles.empty()) {
    // Neither header nor --columns: guess from the first rows.
    std::vector<std::vector<double>> firstRows;
    for (std::size_t i = 0; i < lines.size() && i < 100; ++i) {
      if (Status st = parseRow(lines[i], v, nullptr); !st) return st;
      if (!firstRows.empty() && v.size() != firstRows.front().size())
        return at(path, lines[i].number,
                  "has " + std::to_string(v.size()) + " values, the first line has " +
                      std::to_string(firstRows.front().size()));
      firstRows.push_back(v);
    }
    auto guessed = guessRoles(firstRows.front().size(), firstRows, path);
    if (!guessed) return guessed.status();
    roles = *guessed;
  }
  std::array<bool, kRoles> has{};
  for (Role r : roles)
    if (r != kSkip) has[r] = true;
  if (!has[kX] || !has[kY] || !has[kZ])
    return makeError(ErrorCode::InvalidInput, path + ": the columns (" + describe(roles) +
                                                  ") lack x, y or z; name them in a header or with --columns");
  if ((has[kR] || has[kG] || has[kB]) && !(has[kR] && has[kG] && has[kB]))
    return makeError(ErrorCode::InvalidInput, path + ": colour needs all three of r, g and b");
  if ((has[kNx] || has[kNy] || has[kNz]) && !(has[kNx] && has[kNy] && has[kNz]))
    return makeError(ErrorCode::InvalidInput, path + ": normals need all three of nx, ny and nz");

  // Pass 2: every point line.
  Cloud cloud;
  cloud.points.reserve(lines.size());
  std::vector<Eigen::Vector3d> rgb;
  double maxAbs = 0.0, rgbMax = 0.0, rgbMin = 0.0;
  float maxStored = 0.f;
  std::array<double, kRoles> row{};
  for (const Line& l : lines) {
    if (Status st = parseRow(l, v, &roles); !st) return st;
    row.fill(0.0);
    for (std::size_t c = 0; c < roles.size(); ++c)
      if (roles[c] != kSkip) row[roles[c]] = v[c];
    const Eigen::Vector3d p(row[kX], row[kY], row[kZ]);
    if (p.allFinite()) maxAbs = std::max(maxAbs, p.cwiseAbs().maxCoeff());
    cloud.points.emplace_back((p - offset).cast<float>());
    if (cloud.points.back().allFinite()) maxStored = std::max(maxStored, cloud.points.back().cwiseAbs().maxCoeff());
    if (has[kR]) {
      rgb.emplace_back(row[kR], row[kG], row[kB]);
      rgbMax = std::max(rgbMax, rgb.back().maxCoeff());
      rgbMin = std::min(rgbMin, rgb.back().minCoeff());
    }
    if (has[kNx]) cloud.normals.emplace_back(float(row[kNx]), float(row[kNy]), float(row[kNz]));
    if (has[kIntensity]) cloud.intensity.push_back(float(row[kIntensity]));
  }
  if (Status st = checkCoordinateMagnitude(path, maxStored); !st) return st;
  if (has[kR]) {
    if (rgbMax > 255.0 || rgbMin < 0.0 || !std::isfinite(rgbMax))
      return makeError(ErrorCode::InvalidInput, path + ": colour values must be 0..255 (or 0..1 floats)");
    // 0..1 floats or 0..255 integers, decided over the whole file.
    const double scale = rgbMax <= 1.0 ? 255.0 : 1.0;
    cloud.colors.resize(rgb.size());
    for (std::size_t i = 0; i < rgb.size(); ++i)
      for (int k = 0; k < 3; ++k)
        cloud.colors[i][static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(std::lround(rgb[i][k] * scale));
  }
  if (info) {
    info->lines = cloud.size();
    info->columns = describe(roles);
    info->maxAbsCoordinate = maxAbs;
  }
  return cloud;
}

}  // namespace loopscope::core
