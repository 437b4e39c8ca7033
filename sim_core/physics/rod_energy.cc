#include "sim_core/physics/rod_energy.h"

namespace gw::sim {

void AddTensionStiffness(const WireModel& model, int n, const std::vector<Vec3>& x,
                         BandSystem* system) {
  // Gauss-Newton drops a stretched edge's lateral stiffness T/|e| (I - t t^T); with a stiff
  // EA even a tiny strain makes it comparable to bending and Newton crawls. Added where the
  // edge is in tension (in compression it would make the Hessian indefinite).
  for (int j = 0; j + 2 < n; ++j) {
    const Vec3 e = x[j + 1] - x[j];
    const double l = e.norm(), l0 = model.rest_length_mm[j];
    const double tension = model.axial_stiffness_n[j] * (l - l0) / l0;
    if (tension <= 0) continue;
    const Vec3 t = e / l;
    const Mat3 k = (tension / l) * (Mat3::Identity() - t * t.transpose());
    double kk[9];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) kk[r * 3 + c] = k(r, c);
    }
    system->AddEdgeBlock(j, kk);
  }
}

}  // namespace gw::sim
