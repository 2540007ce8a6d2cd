#include "uneven/mapping/plane_fit.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "uneven/mapping/point_index.hpp"

namespace uneven::mapping {

PlaneFitter::PlaneFitter(const PointIndex& index, const config::MappingConfig& m)
    : index_(index), m_(m) {
  const double e_max = std::max({m.ellipsoid[0], m.ellipsoid[1], m.ellipsoid[2]});
  // The query point moves at most forward_offset from the column centre, and the ellipsoid lies
  // inside the sphere of radius e_max around it.
  column_radius_ = m.forward_offset_m + e_max + 1e-4;
}

void PlaneFitter::gather_column(double x, double y, FitWorkspace& ws) const {
  ws.cx = x;
  ws.cy = y;
  const double r2 = column_radius_ * column_radius_;
  const auto& pts = index_.points();
  // Every point of the buckets' runs is written, and kept when it lies in the disc: about half
  // of the square's points do not, a branch no predictor learns. Behind that branch, push_back
  // made this loop 16 % of a cold field-mountain bench; now 8.5 % (perf, --jobs 1).
  std::size_t bound = 0;
  index_.for_each_run_near(x, y, column_radius_,
                           [&](std::size_t first, std::size_t last) { bound += last - first; });
  if (ws.dx.size() < bound) {
    ws.dx.resize(bound);
    ws.dy.resize(bound);
    ws.dz.resize(bound);
    ws.mask.resize(bound);
    ws.inside.resize(bound);
  }
  float* __restrict dxs = ws.dx.data();
  float* __restrict dys = ws.dy.data();
  float* __restrict dzs = ws.dz.data();
  std::size_t n = 0;
  index_.for_each_run_near(x, y, column_radius_, [&](std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i) {
      const double dx = pts[i].x - x, dy = pts[i].y - y;
      dxs[n] = static_cast<float>(dx);
      dys[n] = static_cast<float>(dy);
      dzs[n] = pts[i].z;
      n += dx * dx + dy * dy > r2 ? 0 : 1;
    }
  });
  ws.count = n;
}

namespace {

/// The candidates inside the ellipsoid (|R (d - q)| < 1, strict, rows of R scaled by the inverse
/// semi-axes), their indices in candidate order in `inside`; returns their count. Branch-free,
/// so the membership test vectorises; built for AVX2 as well, picked at run time where the CPU
/// has it (AVX2 without FMA: the same float operations, so the same members). The moments then
/// run over the members only: skipping a candidate adds what it added before (zero), so the
/// sums are the same to the bit as summing every candidate times a 0/1 mask.
__attribute__((target_clones("avx2", "default"))) std::size_t ellipsoid_members(
    const float* __restrict dxs, const float* __restrict dys, const float* __restrict dzs,
    std::size_t n, float qx, float qy, float qz, const float* r, std::int32_t* __restrict mask,
    std::uint32_t* __restrict inside) {
  const float r00 = r[0], r01 = r[1], r02 = r[2], r10 = r[3], r11 = r[4], r12 = r[5], r20 = r[6],
              r21 = r[7], r22 = r[8];
  for (std::size_t j = 0; j < n; ++j) {
    const float dx = dxs[j] - qx, dy = dys[j] - qy, dz = dzs[j] - qz;
    const float u = r00 * dx + r01 * dy + r02 * dz;
    const float v = r10 * dx + r11 * dy + r12 * dz;
    const float w = r20 * dx + r21 * dy + r22 * dz;
    mask[j] = (u * u + v * v + w * w < 1.0f) ? 1 : 0;
  }
  std::size_t members = 0;
  for (std::size_t j = 0; j < n; ++j) {
    inside[members] = static_cast<std::uint32_t>(j);
    members += static_cast<std::size_t>(mask[j]);
  }
  return members;
}

/// Body frame from the normal and the heading (DESIGN.md 2): y_b = normalize(z_b x x_yaw),
/// x_b = y_b x z_b. A normal parallel to the heading (only after a degenerate fit) falls back to
/// the horizontal lateral axis instead of dividing by zero.
void body_frame(const Eigen::Vector3d& zb, const Eigen::Vector3d& xyaw, Eigen::Vector3d& xb,
                Eigen::Vector3d& yb) {
  yb = zb.cross(xyaw);
  const double n = yb.norm();
  yb = n > 1e-12 ? Eigen::Vector3d(yb / n) : Eigen::Vector3d(-xyaw.y(), xyaw.x(), 0.0);
  xb = yb.cross(zb);
}

}  // namespace

double PlaneFitter::start_height(double px, double py, const FitWorkspace& ws) const {
  if (m_.surface == config::SurfaceChoice::kNearest)
    return index_.points()[index_.nearest_xy(px, py)].z;
  // The lowest or highest point within the smaller xy semi-axis (inside the column: the query
  // point lies within forward_offset of its centre); the nearest where none is that close.
  const double r = std::min(m_.ellipsoid[0], m_.ellipsoid[1]);
  const double qx = px - ws.cx, qy = py - ws.cy;
  const bool lowest = m_.surface == config::SurfaceChoice::kLowest;
  double best = lowest ? INFINITY : -INFINITY;
  for (std::size_t j = 0; j < ws.count; ++j) {
    const double dx = ws.dx[j] - qx, dy = ws.dy[j] - qy;
    if (dx * dx + dy * dy > r * r) continue;
    best = lowest ? std::min(best, static_cast<double>(ws.dz[j]))
                  : std::max(best, static_cast<double>(ws.dz[j]));
  }
  return std::isfinite(best) ? best : index_.points()[index_.nearest_xy(px, py)].z;
}

PlaneFit PlaneFitter::fit(double x, double y, double yaw, FitWorkspace& ws) const {
  const std::size_t n_cand = ws.count;
  const float inv_ex = static_cast<float>(1.0 / m_.ellipsoid[0]);
  const float inv_ey = static_cast<float>(1.0 / m_.ellipsoid[1]);
  const float inv_ez = static_cast<float>(1.0 / m_.ellipsoid[2]);

  PlaneFit fit;
  Eigen::Vector3d zb(0.0, 0.0, 1.0);
  const Eigen::Vector3d xyaw(std::cos(yaw), std::sin(yaw), 0.0);  // the heading, once per pose
  double z = 0.0;
  for (int it = 0; it < m_.iterations; ++it) {
    Eigen::Vector3d xb, yb;
    body_frame(zb, xyaw, xb, yb);
    // The forward shift uses x_b's horizontal components as they are (not renormalised), as the
    // authors do: on a slope it is shorter than forward_offset.
    const double px = x + xb.x() * m_.forward_offset_m;
    const double py = y + xb.y() * m_.forward_offset_m;
    if (it == 0) z = start_height(px, py, ws);
    const double pz = z;

    // Ellipsoid membership in body coordinates, strict < 1, over the column's candidates.
    const float qx = static_cast<float>(px - ws.cx), qy = static_cast<float>(py - ws.cy),
                qz = static_cast<float>(pz);
    const float r00 = static_cast<float>(xb.x()) * inv_ex,
                r01 = static_cast<float>(xb.y()) * inv_ex,
                r02 = static_cast<float>(xb.z()) * inv_ex;
    const float r10 = static_cast<float>(yb.x()) * inv_ey,
                r11 = static_cast<float>(yb.y()) * inv_ey,
                r12 = static_cast<float>(yb.z()) * inv_ey;
    const float r20 = static_cast<float>(zb.x()) * inv_ez,
                r21 = static_cast<float>(zb.y()) * inv_ez,
                r22 = static_cast<float>(zb.z()) * inv_ez;
    const float* __restrict dxs = ws.dx.data();
    const float* __restrict dys = ws.dy.data();
    const float* __restrict dzs = ws.dz.data();
    const float rows[9] = {r00, r01, r02, r10, r11, r12, r20, r21, r22};
    const std::uint32_t* __restrict inside = ws.inside.data();
    const std::size_t members = ellipsoid_members(dxs, dys, dzs, n_cand, qx, qy, qz, rows,
                                                  ws.mask.data(), ws.inside.data());
    // Moments relative to the query point, in double (offsets are below a metre, so the
    // one-pass covariance loses nothing that matters).
    double n = 0, sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
    for (std::size_t k = 0; k < members; ++k) {
      const std::uint32_t j = inside[k];
      const double dx = static_cast<double>(dxs[j]) - qx;
      const double dy = static_cast<double>(dys[j]) - qy;
      const double dz = static_cast<double>(dzs[j]) - qz;
      n += 1.0;
      sx += dx;
      sy += dy;
      sz += dz;
      sxx += dx * dx;
      sxy += dx * dy;
      sxz += dx * dz;
      syy += dy * dy;
      syz += dy * dz;
      szz += dz * dz;
    }
    const int count = static_cast<int>(n + 0.5);
    fit.points = count;
    if (count == 0) {
      // Empty ellipsoid: flat, smooth, at the query height (the authors' rule); unknown ground.
      fit = PlaneFit{pz, 0.0, 0.0, 0.0, 1.0, 0, true};
    } else if (count < m_.min_points) {
      fit = PlaneFit{pz + sz / n, 0.0, 0.0, 0.0, 1.0, count, true};
    } else {
      const double mx = sx / n, my = sy / n, mz = sz / n;
      Eigen::Matrix3d cov;
      cov(0, 0) = sxx / n - mx * mx;
      cov(1, 1) = syy / n - my * my;
      cov(2, 2) = szz / n - mz * mz;
      cov(0, 1) = cov(1, 0) = sxy / n - mx * my;
      cov(0, 2) = cov(2, 0) = sxz / n - mx * mz;
      cov(1, 2) = cov(2, 1) = syz / n - my * mz;
      const double trace = cov.trace();
      fit.z = pz + mz;
      fit.points = count;
      fit.unknown = false;
      if (!(trace > 1e-14)) {
        // All points coincide (one point): no plane. The authors' code gets NaN here and stores
        // sigma 1 with a horizontal normal, i.e. an occupied cell.
        fit.sigma = 1.0;
        fit.a = 1.0;
        fit.b = 0.0;
        fit.c = 0.0;
      } else {
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
        es.computeDirect(cov);
        const Eigen::Vector3d lambda = es.eigenvalues().cwiseMax(0.0);
        Eigen::Vector3d normal = es.eigenvectors().col(0).normalized();
        if (normal.z() < 0.0) normal = -normal;
        fit.a = normal.x();
        fit.b = normal.y();
        fit.c = normal.z();
        fit.sigma = std::min(1.0, m_.sigma_scale * lambda(0) / lambda.sum());
        // Collinear points fix no plane; with min_points >= 3 (a plane needs three points in
        // general position) such a fit counts as too few points.
        if (m_.min_points >= 3 && lambda(1) <= 1e-9 * trace) {
          fit = PlaneFit{pz + mz, 0.0, 0.0, 0.0, 1.0, count, true};
        }
      }
    }
    zb = Eigen::Vector3d(fit.a, fit.b, fit.c);
    z = fit.z;
  }
  return fit;
}

PlaneFit PlaneFitter::fit_pose(double x, double y, double yaw) const {
  FitWorkspace ws;
  gather_column(x, y, ws);
  return fit(x, y, yaw, ws);
}

}  // namespace uneven::mapping
