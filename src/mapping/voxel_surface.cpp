#include "uneven/mapping/voxel_surface.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "uneven/core/error.hpp"

namespace uneven::mapping {

VoxelGrid::VoxelGrid(const std::vector<Point3>& points, double resolution) : res_(resolution) {
  if (points.empty() || !(resolution > 0.0)) throw InputError("voxel grid: no points");
  Eigen::Vector3d lo(points[0].x, points[0].y, points[0].z), hi = lo;
  for (const Point3& p : points) {
    lo = lo.cwiseMin(Eigen::Vector3d(p.x, p.y, p.z));
    hi = hi.cwiseMax(Eigen::Vector3d(p.x, p.y, p.z));
  }
  origin_ = lo;
  nx_ = static_cast<int>(std::floor((hi.x() - lo.x()) / res_)) + 1;
  ny_ = static_cast<int>(std::floor((hi.y() - lo.y()) / res_)) + 1;
  columns_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), {});
  for (const Point3& p : points) {
    const int i = std::min(nx_ - 1, static_cast<int>((p.x - lo.x()) / res_));
    const int j = std::min(ny_ - 1, static_cast<int>((p.y - lo.y()) / res_));
    columns_[static_cast<std::size_t>(i) * ny_ + j].push_back(
        static_cast<long>(std::floor((p.z - lo.z()) / res_)));
  }
  for (auto& c : columns_) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
  }
  build_bits();
}

VoxelGrid::VoxelGrid(const Eigen::Vector3d& origin, int nx, int ny,
                     const std::vector<Eigen::Vector3i>& occupied, double resolution)
    : origin_(origin), res_(resolution), nx_(nx), ny_(ny) {
  columns_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), {});
  for (const auto& v : occupied)
    if (v.x() >= 0 && v.y() >= 0 && v.x() < nx && v.y() < ny)
      columns_[static_cast<std::size_t>(v.x()) * ny_ + v.y()].push_back(v.z());
  for (auto& c : columns_) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
  }
  build_bits();
}

bool VoxelGrid::column(double x, double y, int& i, int& j) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return false;
  const double fx = (x - origin_.x()) / res_, fy = (y - origin_.y()) / res_;
  if (fx < 0.0 || fy < 0.0 || fx >= nx_ || fy >= ny_) return false;
  i = static_cast<int>(fx);
  j = static_cast<int>(fy);
  return true;
}

bool VoxelGrid::in_xy(double x, double y) const {
  int i, j;
  return column(x, y, i, j);
}

void VoxelGrid::build_bits() {
  long lo = 0, hi = -1;
  bool any = false;
  for (const auto& c : columns_)
    if (!c.empty()) {
      lo = any ? std::min(lo, c.front()) : c.front();
      hi = any ? std::max(hi, c.back()) : c.back();
      any = true;
    }
  if (!any) return;
  const double total = static_cast<double>(nx_) * ny_ * static_cast<double>(hi - lo + 1);
  if (total > 4e8) return;  // 50 MB: keep the columns only
  k_min_ = lo;
  nz_ = hi - lo + 1;
  bits_.assign(static_cast<std::size_t>(total / 64.0) + 1, 0);
  for (int i = 0; i < nx_; ++i)
    for (int j = 0; j < ny_; ++j)
      for (long k : columns_[static_cast<std::size_t>(i) * ny_ + j]) {
        const std::size_t b =
            (static_cast<std::size_t>(i) * ny_ + j) * static_cast<std::size_t>(nz_) + (k - k_min_);
        bits_[b >> 6] |= std::uint64_t{1} << (b & 63);
      }
}

bool VoxelGrid::occupied_index(int i, int j, long k) const {
  if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return false;
  if (!bits_.empty()) {
    if (k < k_min_ || k >= k_min_ + nz_) return false;
    const std::size_t b =
        (static_cast<std::size_t>(i) * ny_ + j) * static_cast<std::size_t>(nz_) + (k - k_min_);
    return (bits_[b >> 6] >> (b & 63)) & 1u;
  }
  const auto& c = columns_[static_cast<std::size_t>(i) * ny_ + j];
  return std::binary_search(c.begin(), c.end(), k);
}

Eigen::Vector3d VoxelGrid::centre(int i, int j, long k) const {
  return origin_ + res_ * Eigen::Vector3d(i + 0.5, j + 0.5, static_cast<double>(k) + 0.5);
}

bool VoxelGrid::occupied(const Eigen::Vector3d& p) const {
  int i, j;
  if (!column(p.x(), p.y(), i, j)) return false;
  return occupied_index(i, j, static_cast<long>(std::floor((p.z() - origin_.z()) / res_)));
}

std::optional<Eigen::Vector3d> VoxelGrid::surface(double x, double y) const {
  int i, j;
  if (!column(x, y, i, j)) return std::nullopt;
  const auto& c = columns_[static_cast<std::size_t>(i) * ny_ + j];
  if (c.empty()) return std::nullopt;
  return centre(i, j, c.back());
}

std::optional<SurfacePlane> VoxelGrid::fit(const Eigen::Vector3d& surface,
                                           const PlaneScoreOptions& o) const {
  int ci, cj;
  if (!column(surface.x(), surface.y(), ci, cj)) return std::nullopt;
  const long ck = static_cast<long>(std::floor((surface.z() - origin_.z()) / res_));
  const int k = static_cast<int>(o.radius_m / res_);
  std::vector<Eigen::Vector3d> pts;
  std::vector<Eigen::Vector2d> empty;  // empty columns, in cells
  for (int a = -k; a <= k; ++a)
    for (int b = -k; b <= k; ++b) {
      bool any = false;
      for (int d = -3; d <= 3; ++d)
        if (occupied_index(ci + a, cj + b, ck + d)) {
          pts.push_back(centre(ci + a, cj + b, ck + d));
          any = true;
        }
      if (!any) empty.emplace_back(a, b);
    }
  if (pts.size() < 3) return std::nullopt;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - c) * (p - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Eigen::Vector3d n = es.eigenvectors().col(0);
  if (n.z() < 0.0) n = -n;
  SurfacePlane s;
  s.surface = surface;
  s.normal = n;
  for (const auto& p : pts) s.flatness += std::pow(n.dot(p - c), 4);
  s.flatness /= 1.0 + static_cast<double>(pts.size());
  s.slope_deg = std::acos(std::clamp(n.z(), -1.0, 1.0)) * 180.0 / kPi;
  const double cells = (2.0 * k + 1) * (2.0 * k + 1);
  const double ratio = static_cast<double>(empty.size()) / cells;
  if (ratio > o.ratio_max) {
    s.sparsity = 1.0;
  } else if (ratio > o.ratio_min) {
    Eigen::Vector2d m = Eigen::Vector2d::Zero();
    for (const auto& e : empty) m += e;
    m /= static_cast<double>(empty.size());
    double trace = 0.0;
    for (const auto& e : empty) trace += (e - m).squaredNorm();
    trace /= static_cast<double>(empty.size());
    if (trace > 0.0 && 1.0 / trace > o.conv_thre)
      s.sparsity = (ratio - o.ratio_min) / (o.ratio_max - o.ratio_min);
  }
  s.tau = std::min(1.0, o.w_total * (o.w_flatness * s.flatness + o.w_slope * s.slope_deg +
                                     o.w_sparsity * s.sparsity));
  return s;
}

}  // namespace uneven::mapping
