#include "sim_core/physics/sim_config.h"

namespace gw::sim {

void CheckSimConfig(const gw::config::SimConfig& config, const std::string& prefix,
                    gw::config::ConfigChecker& checker) {
  const auto& wire = config.wire();
  const std::string w = prefix + "wire.";
  checker.Expect(
      wire.tip_length_mm() < wire.total_length_mm(), w + "tip_length_mm",
      "must be shorter than wire.total_length_mm (" + std::to_string(wire.total_length_mm()) + ")");
  checker.Expect(wire.tip_bend_length_mm() <= wire.tip_length_mm(), w + "tip_bend_length_mm",
                 "must not exceed wire.tip_length_mm");
  checker.Expect(wire.tip_edge_length_mm() <= wire.shaft_edge_length_mm(), w + "tip_edge_length_mm",
                 "must not exceed wire.shaft_edge_length_mm");
  checker.Expect(wire.tip_edge_length_mm() <= wire.tip_length_mm() / 3.0, w + "tip_edge_length_mm",
                 "must give the tip at least 3 edges");
  checker.Expect(wire.tip_bending_stiffness_n_mm2() <= wire.shaft_bending_stiffness_n_mm2(),
                 w + "tip_bending_stiffness_n_mm2",
                 "must not exceed wire.shaft_bending_stiffness_n_mm2 (the tip is the soft end)");
  checker.Expect(config.initial_inserted_length_mm() < config.max_inserted_length_mm(),
                 prefix + "initial_inserted_length_mm", "must be below max_inserted_length_mm");
  checker.Expect(config.initial_inserted_length_mm() >= wire.tip_bend_length_mm() + 2.0,
                 prefix + "initial_inserted_length_mm",
                 "must hold the angled tip (tip_bend_length_mm + 2 mm) inside the vessel");
  checker.Expect(config.imaging().source_to_isocenter_mm() < config.imaging().source_to_image_mm(),
                 prefix + "imaging.source_to_isocenter_mm",
                 "must be below imaging.source_to_image_mm (the patient is between them)");
  checker.Expect(config.max_inserted_length_mm() <= wire.total_length_mm(),
                 prefix + "max_inserted_length_mm", "must not exceed wire.total_length_mm");
}

}  // namespace gw::sim
