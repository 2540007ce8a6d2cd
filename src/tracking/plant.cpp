#include "uneven/tracking/plant.hpp"

#include <algorithm>

#include "bullet_plant.hpp"

namespace uneven::tracking {

namespace {

/// CONTRACT.md section 10's robot: the Simulator's state, measured without error.
class KinematicPlant final : public Plant {
 public:
  KinematicPlant(const Ground& ground, const config::TrackingOptions& config)
      : sim_(ground.fitter(), config), v_max_(config.limits.v_max_mps) {}

  void reset(double x, double y, double yaw, double v_planar, double steer) override {
    s_ = VehicleState{};
    s_.x = x;
    s_.y = y;
    s_.yaw = yaw;
    s_.steer = steer;
    const Contact c = sim_.contact(x, y, yaw);
    s_.v = std::clamp(v_planar / c.cos_phi_x, -v_max_, v_max_);
  }

  PlantState measure() override {
    const Contact c = sim_.contact(s_.x, s_.y, s_.yaw);
    PlantState m;
    m.x = s_.x;
    m.y = s_.y;
    m.z = c.z;
    m.yaw = s_.yaw;
    m.v = s_.v;
    m.steer = s_.steer;
    m.cos_phi_x = c.cos_phi_x;
    m.sin_vphi_x = c.sin_vphi_x;
    m.cos_xi = c.cos_xi;
    return m;
  }

  void step(const MotorCommand& u, double dt) override { sim_.step(s_, u, dt); }

  PlantStats stats() const override {
    PlantStats st;
    st.unknown_contacts = sim_.unknown_contacts();
    return st;
  }

 private:
  Simulator sim_;
  double v_max_;
  VehicleState s_;
};

}  // namespace

std::unique_ptr<Plant> make_plant(const Ground& ground, const config::TrackingOptions& config,
                                  const PlantArea& area) {
  if (config.tracking.plant == config::PlantKind::kBullet)
    return make_bullet_plant(ground, config, area);
  return std::make_unique<KinematicPlant>(ground, config);
}

}  // namespace uneven::tracking
