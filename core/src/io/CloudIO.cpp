// PCD/PLY loading through PCL's blob readers, so any field layout is accepted.
#include "loopscope/core/io/CloudIO.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "io/AsciiCloud.hpp"
#include "io/FileSanity.hpp"
#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"

namespace loopscope::core {
namespace fs = std::filesystem;

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return ext;
}

const pcl::PCLPointField* findField(const pcl::PCLPointCloud2& blob, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    for (const auto& f : blob.fields) {
      if (f.name == name) return &f;
    }
  }
  return nullptr;
}

double readScalar(const std::uint8_t* at, std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8: {
      std::int8_t v;
      std::memcpy(&v, at, 1);
      return v;
    }
    case pcl::PCLPointField::UINT8: {
      std::uint8_t v;
      std::memcpy(&v, at, 1);
      return v;
    }
    case pcl::PCLPointField::INT16: {
      std::int16_t v;
      std::memcpy(&v, at, 2);
      return v;
    }
    case pcl::PCLPointField::UINT16: {
      std::uint16_t v;
      std::memcpy(&v, at, 2);
      return v;
    }
    case pcl::PCLPointField::INT32: {
      std::int32_t v;
      std::memcpy(&v, at, 4);
      return v;
    }
    case pcl::PCLPointField::UINT32: {
      std::uint32_t v;
      std::memcpy(&v, at, 4);
      return v;
    }
    case pcl::PCLPointField::FLOAT32: {
      float v;
      std::memcpy(&v, at, 4);
      return v;
    }
    case pcl::PCLPointField::FLOAT64: {
      double v;
      std::memcpy(&v, at, 8);
      return v;
    }
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

std::size_t fieldSize(std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8:
    case pcl::PCLPointField::UINT8:
      return 1;
    case pcl::PCLPointField::INT16:
    case pcl::PCLPointField::UINT16:
      return 2;
    case pcl::PCLPointField::FLOAT64:
      return 8;
    default:
      return 4;
  }
}

Result<Cloud> blobToCloud(const pcl::PCLPointCloud2& blob, const std::string& path, const LoadOptions& options,
                          double* maxAbsCoordinate = nullptr) {
  const auto* fx = findField(blob, {"x"});
  const auto* fy = findField(blob, {"y"});
  const auto* fz = findField(blob, {"z"});
  if (!fx || !fy || !fz) {
    return makeError(ErrorCode::InvalidInput, path + ": no x/y/z fields; a point cloud file needs at least x, y and z");
  }
  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  if (blob.point_step == 0 || blob.data.size() < n * blob.point_step) {
    return makeError(ErrorCode::InvalidInput,
                     path + ": data section is shorter than its header says (truncated file?)");
  }
  for (const auto* f : {fx, fy, fz}) {
    if (f->offset + fieldSize(f->datatype) > blob.point_step) {
      return makeError(ErrorCode::InvalidInput, path + ": field layout is inconsistent");
    }
  }
  const auto* frgb = findField(blob, {"rgb", "rgba"});
  const auto* fnx = findField(blob, {"normal_x", "nx"});
  const auto* fny = findField(blob, {"normal_y", "ny"});
  const auto* fnz = findField(blob, {"normal_z", "nz"});
  const auto* fint = findField(blob, {"intensity", "scalar_intensity"});
  const auto* fvalid = findField(blob, {"color_valid"});
  const bool hasNormals = fnx && fny && fnz;
  // Every field read must lie inside a point (found by fuzz_cloud: a 2-byte "rgb" was read as 4).
  for (const auto* f : {frgb, fnx, fny, fnz, fint, fvalid}) {
    if (f && f->offset + fieldSize(f->datatype) > blob.point_step)
      return makeError(ErrorCode::InvalidInput, path + ": field '" + f->name + "' reaches past the end of a point");
  }
  if (frgb && fieldSize(frgb->datatype) != 4)
    return makeError(ErrorCode::InvalidInput, path + ": field '" + frgb->name + "' must be 4 bytes (packed r, g, b)");

  Cloud cloud;
  cloud.points.resize(n);
  if (frgb) cloud.colors.resize(n);
  if (hasNormals) cloud.normals.resize(n);
  if (fint) cloud.intensity.resize(n);
  if (frgb && fvalid) cloud.colorValid.resize(n);
  double maxAbs = 0.0;
  float maxStored = 0.f;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* pt = blob.data.data() + i * blob.point_step;
    // In double until the offset is off: a FLOAT64 file keeps its survey-scale digits.
    const Eigen::Vector3d p(readScalar(pt + fx->offset, fx->datatype), readScalar(pt + fy->offset, fy->datatype),
                            readScalar(pt + fz->offset, fz->datatype));
    if (p.allFinite()) maxAbs = std::max(maxAbs, p.cwiseAbs().maxCoeff());
    cloud.points[i] = (p - options.offset).cast<float>();
    if (cloud.points[i].allFinite()) maxStored = std::max(maxStored, cloud.points[i].cwiseAbs().maxCoeff());
    if (frgb) {
      std::uint32_t packed;
      std::memcpy(&packed, pt + frgb->offset, 4);
      cloud.colors[i] = {static_cast<std::uint8_t>((packed >> 16) & 0xff),
                         static_cast<std::uint8_t>((packed >> 8) & 0xff), static_cast<std::uint8_t>(packed & 0xff)};
      if (fvalid) cloud.colorValid[i] = readScalar(pt + fvalid->offset, fvalid->datatype) != 0 ? 1 : 0;
    }
    if (hasNormals) {
      cloud.normals[i] = Eigen::Vector3f(static_cast<float>(readScalar(pt + fnx->offset, fnx->datatype)),
                                         static_cast<float>(readScalar(pt + fny->offset, fny->datatype)),
                                         static_cast<float>(readScalar(pt + fnz->offset, fnz->datatype)));
    }
    if (fint) cloud.intensity[i] = static_cast<float>(readScalar(pt + fint->offset, fint->datatype));
  }
  if (maxAbsCoordinate) *maxAbsCoordinate = maxAbs;
  if (Status st = checkCoordinateMagnitude(path, maxStored); !st) return st;
  cloud.width = blob.width;
  cloud.height = blob.height;
  if (cloud.height <= 1) cloud.width = cloud.height = 0;

  if (countFinite(cloud) == 0) {
    return makeError(ErrorCode::Empty, path + ": contains no valid (finite) points");
  }
  if (!options.keepOrganized) cloud = removeNonFinite(cloud);
  return cloud;
}

Result<pcl::PCLPointCloud2> readBlob(const std::string& path, std::string& format) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    return makeError(ErrorCode::NotFound, path + ": file not found");
  }
  if (!fs::is_regular_file(path, ec)) {
    return makeError(ErrorCode::InvalidInput, path + ": not a regular file");
  }
  if (fs::file_size(path, ec) == 0) {
    return makeError(ErrorCode::InvalidInput, path + ": file is empty");
  }
  const std::string ext = lowerExtension(path);
  // PCL reports its own errors on stderr; we convert them into one message instead.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::PCLPointCloud2 blob;
  int rc = -1;
  if (ext == ".pcd" || ext == ".ply") {
    const Status sane = ext == ".pcd" ? checkPcdFile(path) : checkPlyFile(path);
    if (!sane) return sane;
  }
  try {
    if (ext == ".pcd") {
      format = "pcd";
      pcl::PCDReader reader;
      Eigen::Vector4f origin;
      Eigen::Quaternionf orientation;
      int version = 0;
      rc = reader.read(path, blob, origin, orientation, version);
    } else if (ext == ".ply") {
      format = "ply";
      pcl::PLYReader reader;
      Eigen::Vector4f origin;
      Eigen::Quaternionf orientation;
      int version = 0;
      rc = reader.read(path, blob, origin, orientation, version);
    } else {
      return makeError(ErrorCode::InvalidInput, path + ": unknown file type '" + ext +
                                                    "' (supported: .pcd, .ply, .xyz, .txt, .csv, .asc, .pts)");
    }
  } catch (const std::exception& e) {
    return makeError(ErrorCode::InvalidInput, path + ": cannot be parsed (" + e.what() + ")");
  }
  if (rc < 0) {
    return makeError(ErrorCode::InvalidInput,
                     path + ": corrupt or truncated " + format + " file (the reader rejected it)");
  }
  return blob;
}

pcl::PCLPointField makeField(const std::string& name, std::uint32_t offset, std::uint8_t type) {
  pcl::PCLPointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = type;
  f.count = 1;
  return f;
}

}  // namespace

bool isAsciiPointFile(const std::string& path) {
  return isAsciiCloudPath(path);
}

Result<Cloud> loadCloud(const std::string& path, const LoadOptions& options) {
  if (isAsciiCloudPath(path)) {
    auto cloud = readAsciiCloud(path, options.columns, options.offset);
    if (!cloud) return cloud.status();
    if (countFinite(*cloud) == 0) return makeError(ErrorCode::Empty, path + ": contains no valid (finite) points");
    return removeNonFinite(*cloud);
  }
  std::string format;
  auto blob = readBlob(path, format);
  if (!blob) return blob.status();
  return blobToCloud(*blob, path, options);
}

Status saveCloudPcd(const std::string& path, const Cloud& cloud) {
  pcl::PCLPointCloud2 blob;
  std::uint32_t offset = 0;
  for (const char* axis : {"x", "y", "z"}) {
    blob.fields.push_back(makeField(axis, offset, pcl::PCLPointField::FLOAT32));
    offset += 4;
  }
  const std::uint32_t rgbOffset = offset;
  if (cloud.hasColor()) {
    blob.fields.push_back(makeField("rgb", offset, pcl::PCLPointField::FLOAT32));
    offset += 4;
  }
  const std::uint32_t normalOffset = offset;
  if (cloud.hasNormals()) {
    for (const char* axis : {"normal_x", "normal_y", "normal_z"}) {
      blob.fields.push_back(makeField(axis, offset, pcl::PCLPointField::FLOAT32));
      offset += 4;
    }
  }
  const std::uint32_t intensityOffset = offset;
  if (cloud.hasIntensity()) {
    blob.fields.push_back(makeField("intensity", offset, pcl::PCLPointField::FLOAT32));
    offset += 4;
  }
  const bool writeValid = cloud.hasColor() && cloud.colorValid.size() == cloud.size();
  const std::uint32_t validOffset = offset;
  if (writeValid) {
    blob.fields.push_back(makeField("color_valid", offset, pcl::PCLPointField::UINT8));
    offset += 1;
  }
  blob.point_step = offset;
  const bool organized = cloud.isOrganized();
  blob.width = organized ? cloud.width : static_cast<std::uint32_t>(cloud.size());
  blob.height = organized ? cloud.height : 1;
  blob.row_step = blob.point_step * blob.width;
  blob.is_dense = countFinite(cloud) == cloud.size();
  blob.data.assign(static_cast<std::size_t>(blob.point_step) * cloud.size(), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    std::uint8_t* pt = blob.data.data() + i * blob.point_step;
    std::memcpy(pt, cloud.points[i].data(), 12);
    if (cloud.hasColor()) {
      const auto& c = cloud.colors[i];
      const std::uint32_t packed =
          (255u << 24) | (std::uint32_t(c[0]) << 16) | (std::uint32_t(c[1]) << 8) | std::uint32_t(c[2]);
      std::memcpy(pt + rgbOffset, &packed, 4);
    }
    if (cloud.hasNormals()) std::memcpy(pt + normalOffset, cloud.normals[i].data(), 12);
    if (cloud.hasIntensity()) std::memcpy(pt + intensityOffset, &cloud.intensity[i], 4);
    if (writeValid) pt[validOffset] = cloud.colorValid[i];
  }

  // Compressed in memory, then written with ordinary checked writes: PCL's file writer maps the
  // file into memory, and a disk that fills while it copies kills the process with SIGBUS.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::PCDWriter writer;
  std::ostringstream encoded;
  int rc = -1;
  try {
    rc = writer.writeBinaryCompressed(encoded, blob);
  } catch (const std::exception& e) {
    return makeError(ErrorCode::IoError, path + ": encoding failed (" + e.what() + ")");
  }
  if (rc != 0) return makeError(ErrorCode::IoError, path + ": encoding the point cloud failed");
  return writeFileAtomically(path, encoded.str());
}

Result<CloudInfo> inspectCloud(const std::string& path, const LoadOptions& options) {
  CloudInfo info;
  Result<Cloud> cloud = makeError(ErrorCode::InvalidInput, path);
  if (isAsciiCloudPath(path)) {
    AsciiCloudInfo ascii;
    cloud = readAsciiCloud(path, options.columns, options.offset, &ascii);
    if (!cloud) return cloud.status();
    info.format = "ascii";
    info.maxAbsCoordinate = ascii.maxAbsCoordinate;
    info.columns = ascii.columns;
  } else {
    std::string format;
    auto blob = readBlob(path, format);
    if (!blob) return blob.status();
    LoadOptions keep = options;
    keep.keepOrganized = true;
    cloud = blobToCloud(*blob, path, keep, &info.maxAbsCoordinate);
    if (!cloud) return cloud.status();
    info.format = format;
    info.width = blob->width;
    info.height = blob->height;
    if (const auto* fx = findField(*blob, {"x"})) info.float32Coordinates = fx->datatype == pcl::PCLPointField::FLOAT32;
  }
  info.path = path;
  info.storedPoints = cloud->size();
  info.validPoints = countFinite(*cloud);
  info.hasColor = cloud->hasColor();
  info.hasNormals = cloud->hasNormals();
  info.hasIntensity = cloud->hasIntensity();
  info.bounds = computeBounds(*cloud);
  info.resolution = estimateResolution(removeNonFinite(*cloud), 20000);
  return info;
}

}  // namespace loopscope::core
