#pragma once
// ASPRS LAS 1.2-1.4 point clouds, uncompressed (no LAS library is in Debian 12; the format is a
// short, public, fixed layout). Private to the terrain module: load_cloud and save_cloud call
// these by extension.
#include <string>
#include <vector>

#include "uneven/terrain/cloud.hpp"

namespace uneven::terrain::las {

/// Reads x, y, z (scale and offset applied in double) of every point record, keeping only the
/// classes in `classes` when it is not empty (the class of formats 0-5 is the low 5 bits, of
/// formats 6-10 the whole byte). The header's sizes are checked against the file: signature,
/// version 1.2-1.4, header size, offset to the points, record format 0-10 and a record length at
/// least the format's, point count within the file, finite non-zero scales. A compressed (LAZ)
/// record format is refused with the command that decompresses it. Throws InputError naming the
/// file and the field.
WorldCloud read(const std::string& path, const std::vector<int>& classes, LoadReport& rep);

struct WriteOptions {
  int minor_version = 4;   ///< 2, 3 or 4
  int point_format = 6;    ///< 0-10 (0-5 only below 1.4)
  double scale = 0.001;    ///< the coordinate quantum [m]
  int classification = 2;  ///< every point's class (2 = ground)
};

/// Writes a cloud as LAS, offsets the floor of its minimum per axis. Throws InputError when a
/// coordinate does not fit 32 bits at the scale, RunError on a failed write.
void write(const WorldCloud& cloud, const std::string& path, const WriteOptions& options);

}  // namespace uneven::terrain::las
