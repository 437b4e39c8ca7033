// What moves inside a wire manipulator: the translation and rotation axes, behind one interface
// so the emulator can run a kinematic model today and the digital twin can put the simulated
// wire behind it later (the twin's model reports the wire's own insertion and the force at its
// base from sim_core).
//
// RampMotionModel: each axis follows its target velocity with an acceleration limit (an e-stop
// brakes at estop_deceleration, far harder), the translation stops at the hard limit switches
// (travel_min_mm, travel_max_mm), and an optional backlash lets the wire lag the carriage by up
// to backlash_mm when the direction of motion reverses (the encoder measures the carriage).
// Homing drives the carriage back at homing_speed_mm_s to the min switch and puts the encoder's
// zero home_offset_mm inside it (the carriage reads -home_offset_mm there), so a host's soft
// limit at 0 keeps clear of the switch.
#pragma once

namespace gw::manipulator {

struct MotionState {
  double inserted_mm = 0;  // carriage encoder, from the home position
  double rotation_rad = 0;
  double translation_speed_mm_s = 0;
  double rotation_speed_rad_s = 0;
  bool at_min_switch = false, at_max_switch = false;
  double wire_inserted_mm = 0;  // the wire itself (backlash); the twin's insertion
  bool force_valid = false;
  double base_force_n = 0;
};

class MotionModel {
 public:
  virtual ~MotionModel() = default;
  virtual void SetTarget(double translation_mm_s, double rotation_rad_s) = 0;
  // Brakes at the e-stop deceleration and holds; SetTarget resumes.
  virtual void Estop() = 0;
  virtual void StartHoming() = 0;
  virtual bool homing() const = 0;
  virtual void Step(double dt_s) = 0;
  virtual MotionState State() const = 0;
};

struct RampMotionSettings {
  double max_translation_speed_mm_s = 20;
  double max_rotation_speed_rad_s = 12.5;
  double translation_acceleration_mm_s2 = 100;
  double rotation_acceleration_rad_s2 = 60;
  double estop_deceleration_factor = 20;  // times the acceleration
  double travel_min_mm = -2;              // hard limit switches, outside the host's soft limits
  double travel_max_mm = 305;
  double backlash_mm = 0;
  double homing_speed_mm_s = 15;
  double home_offset_mm = 2;
  double start_inserted_mm = 12;  // where the carriage is at power-up (unknown to the host)
  // A base force sensor, and an obstacle the wire's tip meets once the wire is past
  // obstacle_at_mm (in the switches' frame): the force grows as a spring, stiffness times the
  // depth (the kinematic model does not slow down for it; the host's force limit must).
  bool force_sensor = false;
  double obstacle_at_mm = 1e9;  // none
  double obstacle_stiffness_n_per_mm = 0.1;
};

class RampMotionModel : public MotionModel {
 public:
  explicit RampMotionModel(const RampMotionSettings& settings);
  void SetTarget(double translation_mm_s, double rotation_rad_s) override;
  void Estop() override;
  void StartHoming() override;
  bool homing() const override { return homing_; }
  void Step(double dt_s) override;
  MotionState State() const override;

 private:
  RampMotionSettings s_;
  double target_v_ = 0, target_w_ = 0;
  double v_ = 0, w_ = 0;
  double x_, theta_ = 0;  // carriage, from where the encoder counts
  double encoder_zero_ = 0;
  double wire_offset_ = 0;  // wire minus carriage, within +-backlash/2
  bool braking_hard_ = false, homing_ = false;
};

}  // namespace gw::manipulator
