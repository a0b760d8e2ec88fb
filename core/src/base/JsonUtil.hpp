#pragma once
// Private to core: JSON helpers shared by the manifest, settings and results writers.
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "loopscope/core/base/Status.hpp"

namespace loopscope::core::json_util {

using nlohmann::json;

/// The deepest nesting of arrays and objects loopscope reads. No file it writes comes close (a
/// manifest is 5 deep); a file 100,000 deep crashed every reader (recursion in the JSON library
/// and in ours), so deeper text is refused before it is parsed.
constexpr int kMaxJsonDepth = 256;

/// An error naming `origin` when `text` nests arrays / objects deeper than kMaxJsonDepth;
/// scanned without recursion, strings and escapes skipped.
Status checkJsonDepth(const std::string& text, const std::string& origin);

/// Parses a file a person edits (configs, settings): `//` and `/* */` comments are allowed, as in
/// the docs' examples. Throws nlohmann::json::parse_error on bad text; check the depth first.
json parseEdited(const std::string& text);

/// The closest of `known` to `name` by edit distance (within 3 edits, or half the name), or "".
std::string closestName(const std::string& name, const std::vector<std::string>& known);

/// An error naming `where` for the first key of `object` that is not in `known`, with a
/// did-you-mean; a typo in a config must not silently run the defaults.
Status checkKnownKeys(const json& object, const std::vector<std::string>& known, const std::string& where);

/// Runs `parse` and turns a JSON exception (a field of the wrong type deep in a file, e.g. a
/// number where a string belongs, which `value()` and `get()` throw for) into an error naming
/// `origin`, instead of ending the process.
template <class Parse>
auto guardJson(const std::string& origin, Parse&& parse) -> decltype(parse()) {
  try {
    return parse();
  } catch (const nlohmann::json::exception& e) {
    return makeError(ErrorCode::InvalidInput, origin + ": a field has the wrong type or value (" + e.what() + ")");
  }
}

/// A pose as a row-major 4x4 matrix [[r00,r01,r02,tx],...,[0,0,0,1]].
inline json poseToJson(const Eigen::Isometry3d& T) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) {
    json row = json::array();
    for (int c = 0; c < 4; ++c) row.push_back(T.matrix()(r, c));
    rows.push_back(row);
  }
  return rows;
}

/// Parses a 4x4 pose; returns nullopt and sets `why` when the shape or values are wrong.
std::optional<Eigen::Isometry3d> poseFromJson(const json& j, std::string& why);

}  // namespace loopscope::core::json_util
