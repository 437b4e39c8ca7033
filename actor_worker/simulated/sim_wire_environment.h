// SimWireEnvironment: the simulator behind the WireEnvironment interface, and the navigation
// task over it.
#pragma once

#include <memory>

#include "actor_worker/task/navigation_task.h"
#include "actor_worker/task/wire_environment.h"
#include "idl/config/sim.pb.h"
#include "idl/config/task.pb.h"
#include "sim_core/physics/simulator.h"

namespace gw::actor {

class SimWireEnvironment : public WireEnvironment {
 public:
  // The vessel must outlive the environment.
  SimWireEnvironment(const gw::config::SimConfig& sim, const gw::config::TaskConfig& task,
                     const gw::sim::VesselTree& vessel);

  const gw::sim::VesselTree& vessel() const override { return vessel_; }
  Eigen::Vector2d ProjectToImage(const Eigen::Vector3d& p_world_mm) const override;
  double DepthOf(const Eigen::Vector3d& p_world_mm) const override;
  gw::sim::ActionLimits limits() const override { return limits_; }
  double control_period_s() const override { return period_s_; }
  const WireFrame& Reset() override;
  const WireFrame& Step(const gw::sim::Action& action) override;

  gw::sim::Simulator& simulator() { return *simulator_; }

 private:
  void Fill(const gw::sim::StepOutput& out);

  const gw::sim::VesselTree& vessel_;
  double period_s_;
  gw::sim::ActionLimits limits_;
  std::unique_ptr<gw::sim::Simulator> simulator_;
  Eigen::Vector2d origin_;
  double depth_origin_mm_ = 0;
  WireFrame frame_;
};

// The navigation task on a simulator, as an actor config describes it (task + sim blocks).
// The vessel must outlive it.
std::unique_ptr<NavigationTask> MakeSimNavigationTask(const gw::config::TaskConfig& task,
                                                      const gw::config::SimConfig& sim,
                                                      const gw::sim::VesselTree& vessel,
                                                      uint64_t seed);

}  // namespace gw::actor
