#include "loopscope/core/alignment/CorrespondenceCsv.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <optional>
#include <sstream>
#include <vector>

#include "loopscope/core/base/AtomicFile.hpp"

namespace loopscope::core {
namespace {

std::vector<std::string> splitRow(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool any = false;
  for (char c : line) {
    if (c == ',' || c == ';' || c == '\t' || c == ' ' || c == '\r') {
      if (!cell.empty() || (any && c != ' ' && c != '\t' && c != '\r')) cells.push_back(cell);
      if (c == ',' || c == ';') any = true;
      cell.clear();
      continue;
    }
    cell.push_back(c);
  }
  if (!cell.empty()) cells.push_back(cell);
  return cells;
}

std::optional<double> number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// A `# noise_bound_m=B ...` comment: nullopt when the line is another comment; an empty inner
/// value when B is not a finite number > 0.
std::optional<std::optional<double>> noiseBoundComment(const std::string& line) {
  std::size_t i = line.find('#') + 1;
  const auto skipBlanks = [&] {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
  };
  skipBlanks();
  const std::string key = kCsvNoiseBoundKey;
  if (line.compare(i, key.size(), key) != 0) return std::nullopt;
  i += key.size();
  skipBlanks();
  if (i >= line.size() || line[i] != '=') return std::optional<double>{};
  ++i;
  skipBlanks();
  std::size_t end = i;
  while (end < line.size() && line[end] != ' ' && line[end] != '\t' && line[end] != '\r') ++end;
  const auto v = number(line.substr(i, end - i));
  if (!v || *v <= 0.0) return std::optional<double>{};
  return std::optional<std::optional<double>>(std::in_place, *v);
}

bool looksLikeHeader(const std::vector<std::string>& cells) {
  for (const auto& c : cells) {
    if (!c.empty() && (std::isalpha(static_cast<unsigned char>(c[0])) || c[0] == '_') && !number(c)) return true;
  }
  return false;
}

/// Column of each of sx, sy, sz, tx, ty, tz, distance (-1: absent) from a header row.
std::optional<std::array<int, 7>> columnsFromHeader(const std::vector<std::string>& cells) {
  static const std::array<std::array<const char*, 2>, 7> kNames = {{{"source_x", "sx"},
                                                                    {"source_y", "sy"},
                                                                    {"source_z", "sz"},
                                                                    {"target_x", "tx"},
                                                                    {"target_y", "ty"},
                                                                    {"target_z", "tz"},
                                                                    {"descriptor_distance", "distance"}}};
  std::array<int, 7> col;
  col.fill(-1);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    std::string name;
    for (char c : cells[i]) name.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    for (std::size_t k = 0; k < kNames.size(); ++k) {
      if (name == kNames[k][0] || name == kNames[k][1]) col[k] = static_cast<int>(i);
    }
  }
  for (int k = 0; k < 6; ++k) {
    if (col[k] < 0) return std::nullopt;
  }
  return col;
}

}  // namespace

Result<Correspondences> parseCorrespondencesCsv(const std::string& text, const std::string& origin,
                                                CorrespondenceCsvNotes* notes) {
  Correspondences out;
  std::array<int, 7> col = {0, 1, 2, 3, 4, 5, 6};
  bool haveHeader = false, sawRow = false, distances = false, named = false;
  std::size_t plainColumns = 0;  // without a named header every row has the first row's count
  std::size_t lineNo = 0, start = 0;
  const auto fail = [&](const std::string& what) {
    return makeError(ErrorCode::InvalidInput, origin + ": line " + std::to_string(lineNo) + ": " + what);
  };
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    ++lineNo;
    const auto cells = splitRow(line);
    if (!cells.empty() && cells[0].rfind('#', 0) == 0) {
      if (auto bound = noiseBoundComment(line); bound.has_value()) {
        if (!*bound) return fail(std::string("# ") + kCsvNoiseBoundKey + "= needs a finite number > 0 (metres)");
        if (notes) notes->noiseBoundM = **bound;
      }
      continue;
    }
    if (cells.empty()) continue;
    if (!sawRow && !haveHeader && looksLikeHeader(cells)) {
      auto byName = columnsFromHeader(cells);
      if (!byName) {
        const bool plain = cells.size() >= 6 && cells[0] == "sx";
        if (!plain)
          return fail(
              "a header must name source_x, source_y, source_z, target_x, target_y, target_z (as `match --out` "
              "writes) or be sx,sy,sz,tx,ty,tz");
        distances = cells.size() >= 7;
        plainColumns = distances ? 7 : 6;
      } else {
        col = *byName;
        distances = col[6] >= 0;
        named = true;
      }
      haveHeader = true;
      continue;
    }
    if (!sawRow && !haveHeader) {
      if (cells.size() != 6 && cells.size() != 7)
        return fail("expected 6 numbers sx,sy,sz,tx,ty,tz (and optionally a descriptor distance), found " +
                    std::to_string(cells.size()) + " values");
      distances = cells.size() == 7;
      plainColumns = cells.size();
    }
    if (!named && cells.size() != plainColumns)
      return fail("has " + std::to_string(cells.size()) + " values where the rows before have " +
                  std::to_string(plainColumns));
    sawRow = true;
    int needed = 0;
    for (int c : col) needed = std::max(needed, c + 1);
    if (!distances) needed = std::max({col[0], col[1], col[2], col[3], col[4], col[5]}) + 1;
    if (static_cast<int>(cells.size()) < needed)
      return fail("has " + std::to_string(cells.size()) + " values, needs " + std::to_string(needed));
    std::array<double, 7> v{};
    for (int k = 0; k < (distances ? 7 : 6); ++k) {
      auto x = number(cells[static_cast<std::size_t>(col[k])]);
      if (!x) return fail("'" + cells[static_cast<std::size_t>(col[k])].substr(0, 32) + "' is not a finite number");
      v[k] = *x;
    }
    if (out.size() >= kMaxCsvCorrespondences)
      return fail("more than " + std::to_string(kMaxCsvCorrespondences) + " correspondences; cap them first");
    out.src.emplace_back(v[0], v[1], v[2]);
    out.tgt.emplace_back(v[3], v[4], v[5]);
    if (distances) out.descriptorDistance.push_back(static_cast<float>(v[6]));
  }
  if (out.empty()) return makeError(ErrorCode::InvalidInput, origin + ": no correspondences (no data rows)");
  return out;
}

std::string noiseBoundCsvComment(double noiseBoundM) {
  std::ostringstream os;
  os << std::setprecision(9) << "# " << kCsvNoiseBoundKey << "=" << noiseBoundM
     << " (the coarse noise bound align uses on these submaps; loopscope-batch coarse reads it)\n";
  return os.str();
}

Result<Correspondences> readCorrespondencesCsv(const std::string& path, CorrespondenceCsvNotes* notes) {
  auto text = readWholeFile(path);
  if (!text) return text.status();
  return parseCorrespondencesCsv(*text, path, notes);
}

}  // namespace loopscope::core
