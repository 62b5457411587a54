#pragma once
/// @file
/// Reading and writing point clouds from files (PCD, PLY). PCL is used inside the
/// implementation only; nothing here exposes it.
///
/// Field mapping on read:
/// - x, y, z (required) -> Point::x/y/z [m], in the frame the file was recorded in (usually the
///   sensor frame; PointCloud::frame is Sensor unless the file says otherwise, see writePcd).
/// - intensity (optional, any numeric type) -> Point::intensity.
/// - ring, or channel (the tier4/nebula driver name) -> Point::ring.
/// - return_type (optional). In a nebula cloud (one with a `channel` field) it holds the nebula
///   `drivers::ReturnType` code and is mapped by role in a dual-return firing:
///     FIRST_WEAK (4), FIRST_STRONGEST (9) -> Strongest (the nearer return: dust is here);
///     LAST_WEAK (5), LAST_STRONGEST (10)  -> Last (the farther return: the wall behind);
///     IDENTICAL (6)                       -> Both;
///     UNKNOWN (0), single-mode LAST/FIRST/STRONGEST (1-3), SECOND/SECONDSTRONGEST (7-8) and
///     anything else -> Single.
///   Otherwise it holds burrow::ReturnType codes (0-3, as written by writePcd); others -> Single.
/// NaN points are kept: filtering is the CloudProcessor's job.

#include <expected>
#include <filesystem>
#include <string>

#include "burrow/core/point_cloud.hpp"

namespace burrow::io {

/// Reads a .pcd (ascii, binary or binary_compressed) or .ply file, chosen by the extension
/// (case-insensitive).
/// @return the cloud, or an error naming the file and the problem (missing, unreadable,
///         unsupported extension, malformed header, missing x/y/z, truncated data, more points
///         than the file can hold). Never throws, never crashes on bad input.
/// Thread safety: safe to call concurrently on different files.
std::expected<PointCloud, std::string> readPointCloud(const std::filesystem::path& path);

/// Writes a binary PCD with fields x y z intensity (float32), ring (uint16) and return_type
/// (uint8, burrow::ReturnType codes). The stamp and frame are stored in a header comment and
/// restored by readPointCloud. Overwrites an existing file.
/// @return nothing, or an error naming the file.
std::expected<void, std::string> writePcd(const std::filesystem::path& path,
                                          const PointCloud& cloud);

}  // namespace burrow::io
