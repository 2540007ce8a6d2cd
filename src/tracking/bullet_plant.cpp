#include "bullet_plant.hpp"

#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <string>
#include <tuple>

#include "uneven/core/error.hpp"
#include "uneven/core/text.hpp"
#include "uneven/core/types.hpp"

#ifndef BT_USE_DOUBLE_PRECISION
#error "the bullet plant needs Bullet's double-precision build (pkg-config bullet-float64)"
#endif

namespace uneven::tracking {

double HeightGrid::height(double x, double y) const {
  const double fx = std::clamp((x - x0) / res, 0.0, nx - 1.0);
  const double fy = std::clamp((y - y0) / res, 0.0, ny - 1.0);
  const int i = std::min(static_cast<int>(fx), nx - 2), j = std::min(static_cast<int>(fy), ny - 2);
  const double u = fx - i, w = fy - j;
  const auto at = [this](int a, int b) { return z[static_cast<std::size_t>(b) * nx + a]; };
  return (1 - w) * ((1 - u) * at(i, j) + u * at(i + 1, j)) +
         w * ((1 - u) * at(i, j + 1) + u * at(i + 1, j + 1));
}

HeightGrid build_height_grid(const mapping::PointIndex& index, const PlantArea& area, double res,
                             double scan_radius, config::UnknownPolicy policy) {
  HeightGrid g;
  g.res = res;
  g.x0 = area.x_min;
  g.y0 = area.y_min;
  g.nx = std::max(2, static_cast<int>(std::ceil((area.x_max - area.x_min) / res)) + 1);
  g.ny = std::max(2, static_cast<int>(std::ceil((area.y_max - area.y_min) / res)) + 1);
  const double nodes = static_cast<double>(g.nx) * g.ny;
  if (nodes > 4e7)
    throw InputError("tracking.plant bullet: a heightfield of " + std::to_string(g.nx) + " x " +
                     std::to_string(g.ny) + " nodes (" + format_double(area.x_max - area.x_min) +
                     " x " + format_double(area.y_max - area.y_min) + " m at " +
                     format_double(res) +
                     " m) exceeds 4e7 nodes; raise mapping.xy_resolution "
                     "or use tracking.plant kinematic");
  const std::size_t n = static_cast<std::size_t>(g.nx) * g.ny;
  g.z.assign(n, 0.0);
  std::vector<char> known(n, 0);
  const auto& pts = index.points();
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x0 + i * res, y = g.y0 + j * res;
      // Normal equations of z = a + b dx + c dy over the points in the node's square.
      double s1 = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0, sz = 0, sxz = 0, syz = 0;
      double zlo = 1e300, zhi = -1e300;
      index.for_each_near(x, y, res, [&](std::size_t k) {
        const double dx = pts[k].x - x, dy = pts[k].y - y;
        if (std::abs(dx) > res || std::abs(dy) > res) return;
        const double z = pts[k].z;
        zlo = std::min(zlo, z);
        zhi = std::max(zhi, z);
        s1 += 1;
        sx += dx;
        sy += dy;
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
        sz += z;
        sxz += dx * z;
        syz += dy * z;
      });
      if (s1 == 0) continue;
      const std::size_t k = static_cast<std::size_t>(j) * g.nx + i;
      known[k] = 1;
      const double mean = sz / s1;
      // Cramer's rule on the 3 x 3 system; a near-singular spread falls back to the mean.
      const double det =
          s1 * (sxx * syy - sxy * sxy) - sx * (sx * syy - sxy * sy) + sy * (sx * sxy - sxx * sy);
      const double scale = s1 * std::pow(res, 4);
      if (s1 < 3 || !(std::abs(det) > 1e-6 * scale)) {
        g.z[k] = mean;
        continue;
      }
      const double det_a = sz * (sxx * syy - sxy * sxy) - sx * (sxz * syy - sxy * syz) +
                           sy * (sxz * sxy - sxx * syz);
      // Within the points' own heights: a plane through a few points on one side of the node
      // (the edge of a scan) must not extrapolate into a spike.
      g.z[k] = std::clamp(det_a / det, zlo, zhi);
    }
  }
  // Unknown nodes: the mean of known 8-neighbours, one layer at a time.
  std::vector<std::size_t> layer;
  std::vector<char> was_unknown(n);
  for (std::size_t k = 0; k < n; ++k) was_unknown[k] = !known[k];
  g.unknown_nodes = std::count(was_unknown.begin(), was_unknown.end(), 1);
  long left = g.unknown_nodes;
  if (left == static_cast<long>(n)) left = 0;  // no point at all: flat ground at z = 0
  while (left > 0) {
    layer.clear();
    std::vector<double> value;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t k = static_cast<std::size_t>(j) * g.nx + i;
        if (known[k]) continue;
        double sum = 0;
        int cnt = 0;
        for (int b = std::max(0, j - 1); b <= std::min(g.ny - 1, j + 1); ++b)
          for (int a = std::max(0, i - 1); a <= std::min(g.nx - 1, i + 1); ++a) {
            const std::size_t q = static_cast<std::size_t>(b) * g.nx + a;
            if (known[q]) {
              sum += g.z[q];
              ++cnt;
            }
          }
        if (cnt > 0) {
          layer.push_back(k);
          value.push_back(sum / cnt);
        }
      }
    for (std::size_t m = 0; m < layer.size(); ++m) {
      g.z[layer[m]] = value[m];
      known[layer[m]] = 1;
    }
    left -= static_cast<long>(layer.size());
  }
  // The layers give a first guess whose fronts meet in ridges (a hole between ground at 0.3 m
  // and at 0.7 m gets a 0.4 m step); relax the filled nodes to the smooth membrane through the
  // scanned ones (Laplace's equation, successive over-relaxation).
  if (g.unknown_nodes > 0 && g.unknown_nodes < static_cast<long>(n)) {
    constexpr double kOmega = 1.9;
    for (int sweep = 0; sweep < 2000; ++sweep) {
      double change = 0.0;
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const std::size_t k = static_cast<std::size_t>(j) * g.nx + i;
          if (!was_unknown[k]) continue;
          double sum = 0;
          int cnt = 0;
          if (i > 0) sum += g.z[k - 1], ++cnt;
          if (i + 1 < g.nx) sum += g.z[k + 1], ++cnt;
          if (j > 0) sum += g.z[k - g.nx], ++cnt;
          if (j + 1 < g.ny) sum += g.z[k + g.nx], ++cnt;
          const double delta = kOmega * (sum / cnt - g.z[k]);
          g.z[k] += delta;
          change = std::max(change, std::abs(delta));
        }
      if (change < 1e-5) break;
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!was_unknown[k]) continue;
    const double x = g.x0 + static_cast<double>(k % g.nx) * res;
    const double y = g.y0 + static_cast<double>(k / g.nx) * res;
    const Point3& p = pts[index.nearest_xy(x, y)];
    if (std::hypot(p.x - x, p.y - y) <= scan_radius) continue;
    ++g.unscanned_nodes;
    if (policy == config::UnknownPolicy::kOccupied) g.z[k] += kUnknownWallHeight;
  }
  return g;
}

namespace {

constexpr double kGravityZ = -kGravity;
constexpr double kSuspensionRest_m = 0.05;    // spring length at rest [m]
constexpr double kSuspensionTravel_m = 0.04;  // travel either way from rest [m]
constexpr int kFrictionIterations = 8;        // sequential-impulse sweeps over the four tyres

/// The robot's geometry and the derived suspension constants.
struct Geometry {
  double wheelbase, track, radius, mass;
  double sag;         ///< static compression per wheel [m]
  double com_height;  ///< centre of mass above the ground at rest [m]

  explicit Geometry(const config::TrackingOptions& c)
      : wheelbase(c.vehicle.wheelbase_m),
        track(c.tracking.track_m),
        radius(c.tracking.wheel_radius_m),
        mass(c.tracking.mass_kg),
        sag(std::min(c.tracking.mass_kg * kGravity / (4.0 * c.tracking.suspension_stiffness_npm),
                     0.9 * kSuspensionTravel_m)),
        // The hardpoints sit at the centre of mass's height.
        com_height(c.tracking.wheel_radius_m + kSuspensionRest_m - sag) {}
};

/// btRaycastVehicle with its tyre model replaced. Bullet's stock model cancels the sideways
/// velocity a wheel has now, so gravity adds it again before the next step and the car creeps
/// down any side slope at a rate proportional to the time step (../shared/STACK.md). Here each
/// tyre's impulse targets the velocity that gravity will add during the next step too, the four
/// tyres are solved together by sequential impulses, and each tyre's impulse (drive, braking and
/// side force together) is capped at mu * F_z * h: beyond it the tyre slides.
class TyreVehicle : public btRaycastVehicle {
 public:
  TyreVehicle(const btVehicleTuning& tuning, btRigidBody* chassis, btVehicleRaycaster* raycaster,
              double mu)
      : btRaycastVehicle(tuning, chassis, raycaster), mu_(mu) {}

  /// Wheel angles (front wheels steered, rear straight), the total drive force, and whether the
  /// wheels are held.
  void set_inputs(const std::array<double, 4>& angles, double drive_force, bool brake) {
    angles_ = angles;
    drive_force_ = drive_force;
    brake_ = brake;
    for (int i = 0; i < 4; ++i) setSteeringValue(angles[i], i);
  }
  long airborne = 0, sliding = 0;

  void updateFriction(btScalar h) override {
    btRigidBody* body = getRigidBody();
    const btMatrix3x3& basis = body->getCenterOfMassTransform().getBasis();
    const btVector3 gravity(0, 0, kGravityZ);
    struct Tyre {
      btVector3 pos, rel, f, s;
      double mf, ms, fz, cap, jf = 0, js = 0, vf_target, vs_target;
    };
    std::array<Tyre, 4> tyres;
    int n = 0;
    for (int i = 0; i < getNumWheels(); ++i) {
      const btWheelInfo& w = getWheelInfo(i);
      if (!w.m_raycastInfo.m_isInContact) {
        ++airborne;
        continue;
      }
      Tyre& t = tyres[n++];
      const btVector3& normal = w.m_raycastInfo.m_contactNormalWS;
      const btVector3 heading = basis * btVector3(std::cos(angles_[i]), std::sin(angles_[i]), 0);
      t.f = (heading - normal * normal.dot(heading)).normalized();
      t.s = normal.cross(t.f);
      t.pos = w.m_raycastInfo.m_contactPointWS;
      t.rel = t.pos - body->getCenterOfMassPosition();
      t.mf = 1.0 / body->computeImpulseDenominator(t.pos, t.f);
      t.ms = 1.0 / body->computeImpulseDenominator(t.pos, t.s);
      t.fz = std::clamp(w.m_wheelsSuspensionForce, 0.0, w.m_maxSuspensionForce);
      t.cap = mu_ * t.fz * h;
      // Gravity adds g_t h to every point's velocity before the next positions are integrated.
      t.vf_target = -gravity.dot(t.f) * h;
      t.vs_target = -gravity.dot(t.s) * h;
    }
    if (n == 0) return;
    // The four wheels are speed-controlled (the authors' model: a velocity controller per wheel
    // joint), so the drive force goes where the load is: shared in proportion to F_z.
    double fz_sum = 0.0;
    for (int k = 0; k < n; ++k) fz_sum += tyres[k].fz;
    std::array<bool, 4> capped{};
    for (int it = 0; it < kFrictionIterations; ++it) {
      for (int k = 0; k < n; ++k) {
        Tyre& t = tyres[k];
        const btVector3 v = body->getVelocityInLocalPoint(t.rel);
        double js = t.js - (v.dot(t.s) - t.vs_target) * t.ms;
        double jf = brake_ ? t.jf - (v.dot(t.f) - t.vf_target) * t.mf
                           : (fz_sum > 0 ? drive_force_ * h * t.fz / fz_sum : 0.0);
        const double norm = std::hypot(jf, js);
        capped[k] = norm > t.cap;
        if (capped[k]) {
          const double scale = norm > 0 ? t.cap / norm : 0.0;
          jf *= scale;
          js *= scale;
        }
        body->applyImpulse(t.f * (jf - t.jf) + t.s * (js - t.js), t.rel);
        t.jf = jf;
        t.js = js;
      }
    }
    for (int k = 0; k < n; ++k) sliding += capped[k];
  }

 private:
  double mu_;
  std::array<double, 4> angles_{};
  double drive_force_ = 0.0;
  bool brake_ = false;
};

class BulletPlant final : public Plant {
 public:
  BulletPlant(const Ground& ground, const config::TrackingOptions& config, const PlantArea& area)
      : geo_(config),
        vehicle_cfg_(config.vehicle),
        limits_(config.limits),
        tc_(config.tracking),
        grid_(build_height_grid(ground.index(), area, config.mapping.xy_resolution,
                                std::max(config.mapping.ellipsoid[0], config.mapping.ellipsoid[1]),
                                config.mapping.unknown_policy)),
        steps_per_second_(config.tracking.physics_hz) {
    collision_config_ = std::make_unique<btDefaultCollisionConfiguration>();
    dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_config_.get());
    broadphase_ = std::make_unique<btDbvtBroadphase>();
    solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
    world_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                       solver_.get(), collision_config_.get());
    world_->setGravity(btVector3(0, 0, kGravityZ));

    // Terrain: Bullet centres a heightfield on its box, so the body sits at the box's centre.
    const auto [zmin, zmax] = std::minmax_element(grid_.z.begin(), grid_.z.end());
    const double lo = *zmin - 1.0, hi = *zmax + 1.0;
    terrain_shape_ = std::make_unique<btHeightfieldTerrainShape>(grid_.nx, grid_.ny, grid_.z.data(),
                                                                 lo, hi, 2, false);
    terrain_shape_->setLocalScaling(btVector3(grid_.res, grid_.res, 1.0));
    btTransform tt;
    tt.setIdentity();
    tt.setOrigin(btVector3(grid_.x0 + 0.5 * (grid_.nx - 1) * grid_.res,
                           grid_.y0 + 0.5 * (grid_.ny - 1) * grid_.res, 0.5 * (lo + hi)));
    // A static rigid body, not a bare collision object: the vehicle's raycaster only reports
    // hits on rigid bodies.
    btRigidBody::btRigidBodyConstructionInfo ground_info(0.0, nullptr, terrain_shape_.get());
    ground_info.m_startWorldTransform = tt;
    ground_info.m_friction = tc_.friction_mu;
    terrain_ = std::make_unique<btRigidBody>(ground_info);
    world_->addRigidBody(terrain_.get());

    // Chassis: the authors' 0.28 x 0.05 x 0.03 m body collides; the inertia is that of the
    // whole robot's footprint (wheels included), as one body of the total mass.
    chassis_shape_ = std::make_unique<btBoxShape>(btVector3(0.14, 0.025, 0.015));
    chassis_shape_->setMargin(0.005);
    btVector3 inertia;
    btBoxShape footprint(
        btVector3(0.5 * geo_.wheelbase + geo_.radius, 0.5 * geo_.track + 0.015, 0.05));
    footprint.calculateLocalInertia(geo_.mass, inertia);
    btRigidBody::btRigidBodyConstructionInfo info(geo_.mass, nullptr, chassis_shape_.get(),
                                                  inertia);
    info.m_friction = 0.5;
    chassis_ = std::make_unique<btRigidBody>(info);
    chassis_->setActivationState(DISABLE_DEACTIVATION);
    world_->addRigidBody(chassis_.get());

    btRaycastVehicle::btVehicleTuning tuning;
    const double stiffness = tc_.suspension_stiffness_npm / geo_.mass;  // Bullet: per unit mass
    tuning.m_suspensionStiffness = stiffness;
    // Critical damping per wheel (a quarter of the mass on one spring), per unit mass.
    tuning.m_suspensionDamping = tuning.m_suspensionCompression =
        tc_.suspension_damping_ratio * std::sqrt(stiffness);
    tuning.m_maxSuspensionTravelCm = 100.0 * kSuspensionTravel_m;
    tuning.m_maxSuspensionForce = 50.0 * geo_.mass * kGravity;
    raycaster_ = std::make_unique<btDefaultVehicleRaycaster>(world_.get());
    vehicle_ =
        std::make_unique<TyreVehicle>(tuning, chassis_.get(), raycaster_.get(), tc_.friction_mu);
    vehicle_->setCoordinateSystem(1, 2, 0);  // right = y (axle points right), up = z, forward = x
    const double hx = 0.5 * geo_.wheelbase, hy = 0.5 * geo_.track;
    for (const auto& [x, y, front] : {std::tuple{hx, hy, true}, std::tuple{hx, -hy, true},
                                      std::tuple{-hx, hy, false}, std::tuple{-hx, -hy, false}})
      vehicle_->addWheel(btVector3(x, y, 0), btVector3(0, 0, -1), btVector3(0, -1, 0),
                         kSuspensionRest_m, geo_.radius, tuning, front);
    world_->addAction(vehicle_.get());
  }

  ~BulletPlant() override {
    world_->removeAction(vehicle_.get());
    world_->removeRigidBody(chassis_.get());
    world_->removeRigidBody(terrain_.get());
  }

  void reset(double x, double y, double yaw, double v_planar, double steer) override {
    // The ground plane under the robot, from the heightfield over the wheelbase.
    const btVector3 heading(std::cos(yaw), std::sin(yaw), 0);
    const double mx = x + heading.x() * 0.5 * geo_.wheelbase,
                 my = y + heading.y() * 0.5 * geo_.wheelbase;
    const double d = std::max(0.5 * geo_.wheelbase, 2 * grid_.res);
    const double zx = (grid_.height(mx + d, my) - grid_.height(mx - d, my)) / (2 * d);
    const double zy = (grid_.height(mx, my + d) - grid_.height(mx, my - d)) / (2 * d);
    const btVector3 up = btVector3(-zx, -zy, 1).normalized();
    const btVector3 xb = (heading - up * up.dot(heading)).normalized();
    const btVector3 yb = up.cross(xb);
    const double z_axle = grid_.height(mx, my) + zx * (x - mx) + zy * (y - my);
    const btVector3 axle_ground(x, y, z_axle);
    btMatrix3x3 basis(xb.x(), yb.x(), up.x(), xb.y(), yb.y(), up.y(), xb.z(), yb.z(), up.z());
    btTransform t(basis, axle_ground + xb * (0.5 * geo_.wheelbase) + up * geo_.com_height);
    chassis_->setCenterOfMassTransform(t);
    // At most the robot's speed limit, as the kinematic plant's reset (a reference that starts
    // faster is one the robot cannot follow: it must show as tracking error).
    const double v_body = std::clamp(v_planar / std::max(1e-6, std::hypot(xb.x(), xb.y())),
                                     -limits_.v_max_mps, limits_.v_max_mps);
    const double yaw_rate = v_body * std::tan(steer) / geo_.wheelbase;
    chassis_->setLinearVelocity(xb * v_body + yb * (yaw_rate * 0.5 * geo_.wheelbase));
    chassis_->setAngularVelocity(up * yaw_rate);
    chassis_->clearForces();
    vehicle_->resetSuspension();
    steer_ = steer;
    yaw_ = yaw;
    time_ = 0.0;
    pending_.clear();
    initial_.accel = kGravity * xb.z();  // holds the speed until the first command arrives
    initial_.steer_setpoint = steer;
    initial_.brake = false;
  }

  PlantState measure() override {
    const btTransform& t = chassis_->getCenterOfMassTransform();
    const btMatrix3x3& b = t.getBasis();
    const btVector3 xb = b.getColumn(0), zb = b.getColumn(2);
    const btVector3 axle = t(btVector3(-0.5 * geo_.wheelbase, 0, -geo_.com_height));
    PlantState m;
    m.x = axle.x();
    m.y = axle.y();
    m.z = axle.z();
    yaw_ += wrap_angle(std::atan2(xb.y(), xb.x()) - yaw_);
    m.yaw = yaw_;
    // Wheel odometry: the rear axle's hardpoint (at the centre of mass's height), so that the
    // body's pitching on its springs does not enter the speed the drive's loop closes on.
    m.v = chassis_->getVelocityInLocalPoint(b * btVector3(-0.5 * geo_.wheelbase, 0, 0)).dot(xb);
    m.steer = steer_;
    m.cos_phi_x = std::hypot(xb.x(), xb.y());
    m.sin_vphi_x = xb.z();
    m.cos_xi = zb.z();
    return m;
  }

  void step(const MotorCommand& u, double dt) override {
    pending_.push_back({time_, u});
    const int n = std::max(1, static_cast<int>(std::lround(dt * steps_per_second_)));
    const double h = dt / n;
    for (int k = 0; k < n; ++k) {
      const MotorCommand& cmd = command_at(time_);
      steer_ = steer_servo(steer_, cmd.steer_setpoint, h, vehicle_cfg_);
      vehicle_->set_inputs(wheel_angles(), drive_force(cmd), cmd.brake);
      world_->stepSimulation(h, 0);  // maxSubSteps 0: exactly one step of h
      time_ += h;
      ++physics_steps_;
    }
  }

  PlantStats stats() const override {
    PlantStats s;
    s.physics_steps = physics_steps_;
    s.wheel_steps_airborne = vehicle_->airborne;
    s.wheel_steps_sliding = vehicle_->sliding;
    return s;
  }

 private:
  /// The command issued latency_s ago (the first one, or the reset's hold, before that).
  const MotorCommand& command_at(double t) {
    const double due = t - tc_.latency_s + 1e-9;
    while (pending_.size() > 1 && pending_[1].first <= due) pending_.pop_front();
    if (pending_.empty() || pending_.front().first > due) return initial_;
    return pending_.front().second;
  }

  /// Ackermann: each front wheel points at the turning centre on the rear axle's line.
  std::array<double, 4> wheel_angles() const {
    const double tan_d = std::tan(steer_), l = geo_.wheelbase, half = 0.5 * geo_.track;
    return {std::atan2(l * tan_d, l - half * tan_d), std::atan2(l * tan_d, l + half * tan_d), 0.0,
            0.0};
  }

  /// Total drive force: the motor's acceleration (clamped at a_lon, as the kinematic plant's)
  /// times the mass, within drive_force_max_n; at limits.v_max_mps the motor gives no more than
  /// holding the speed takes.
  double drive_force(const MotorCommand& cmd) const {
    double f = geo_.mass * std::clamp(cmd.accel, -limits_.a_lon_mps2, limits_.a_lon_mps2);
    f = std::clamp(f, -tc_.drive_force_max_n, tc_.drive_force_max_n);
    const btMatrix3x3& b = chassis_->getCenterOfMassTransform().getBasis();
    const btVector3 xb = b.getColumn(0);
    const double v = chassis_->getLinearVelocity().dot(xb);
    const double hold = geo_.mass * kGravity * xb.z();
    if (v >= limits_.v_max_mps && f > 0) f = std::min(f, std::max(0.0, hold));
    if (v <= -limits_.v_max_mps && f < 0) f = std::max(f, std::min(0.0, hold));
    return f;
  }

  Geometry geo_;
  config::VehicleConfig vehicle_cfg_;
  config::LimitsConfig limits_;
  config::TrackingConfig tc_;
  HeightGrid grid_;
  double steps_per_second_;
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::unique_ptr<btHeightfieldTerrainShape> terrain_shape_;
  std::unique_ptr<btRigidBody> terrain_;
  std::unique_ptr<btBoxShape> chassis_shape_;
  std::unique_ptr<btRigidBody> chassis_;
  std::unique_ptr<btDefaultVehicleRaycaster> raycaster_;
  std::unique_ptr<TyreVehicle> vehicle_;
  double steer_ = 0.0, yaw_ = 0.0, time_ = 0.0;
  long physics_steps_ = 0;
  std::deque<std::pair<double, MotorCommand>> pending_;
  MotorCommand initial_;
};

}  // namespace

std::unique_ptr<Plant> make_bullet_plant(const Ground& ground,
                                         const config::TrackingOptions& config,
                                         const PlantArea& area) {
  return std::make_unique<BulletPlant>(ground, config, area);
}

}  // namespace uneven::tracking
