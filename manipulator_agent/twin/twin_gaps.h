// The digital twin's sim-to-real gaps (idl/config/twin.proto) applied to what gw-twin builds:
// the phantom's geometry, the real wire and wall, the C-arm as it really stands against the
// registration, the detector dose, and the device. Each gap changes only the twin; the tracker
// and the testbench keep the model the policy trained on, which is the point.
#pragma once

#include "idl/config/config_loader.h"
#include "idl/config/sim.pb.h"
#include "idl/config/twin.pb.h"
#include "manipulator_agent/twin/twin_motion_model.h"
#include "sim_core/anatomy/vessel_tree.h"
#include "sim_core/imaging/carm.h"

namespace gw::manipulator {

// Beyond the schema's bounds: nothing yet that the bounds do not say; kept so gw-config and
// gw-twin check the same way.
void CheckTwinConfig(const gw::config::TwinConfig& config, gw::config::ConfigChecker& checker);

// The phantom: the model's spec with the geometry gap drawn (the model itself when all sd are 0).
gw::sim::VesselSpec PhantomSpec(const gw::sim::VesselSpec& model,
                                const gw::config::TwinGapsConfig& gaps);
// The simulator config of the real wire and wall: stiffness and friction scaled, and no drive
// ramp (the twin's carriage is the drive).
gw::config::SimConfig PhantomSimConfig(const gw::config::SimConfig& model,
                                       const gw::config::TwinGapsConfig& gaps);
// The C-arm as it really images the phantom, from the registered one: shifted across the
// image, turned about the patient's long axis, and with another magnification.
gw::sim::CArmGeometry RealCArm(const gw::sim::CArmGeometry& registered,
                               const gw::config::TwinGapsConfig& gaps);
// The device gaps on the twin's carriage and rollers.
void ApplyDeviceGaps(const gw::config::TwinGapsConfig& gaps, TwinSettings* settings);

}  // namespace gw::manipulator
