// The CMM's QLV muscle (materials/muscles_cmm_qlv.k, written by scripts/fit_qlv_muscle.py)
// against the Ogden + Prony muscle it was fitted to (materials/muscles_cmm.k), both read from the
// case decks. Closed forms written here, for incompressible uniaxial stretch l (lateral 1/sqrt l):
//   Ogden:          sigma_1 - sigma_2 = sum_j mu_j (l^a_j - l^(-a_j/2))
//   QLV relaxed:    sigma_1 - sigma_2 = l^2 p(e_1) - l^-1 p(e_2),  p(e) = sum_n C_n e^n,
//                   e_i = (l_i^2 - 1)/2 (FORM 1 relaxes to the elastic response; the isochoric
//                   projection adds the same pressure to both principal stresses)
// and the instantaneous small-strain shear moduli G0 + sum G_i (Ogden + Prony) and
// (1 + sum G_k) C1/2 (QLV, FORM 1).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <variant>

#include "neckdyn/deck/reader.hpp"
#include "neckdyn/model/model.hpp"

namespace {

using namespace neckdyn;
namespace fs = std::filesystem;

const Material& material_of_part(const Model& m, int64_t pid) {
  for (const Part& p : m.parts)
    if (p.id == pid) return m.materials[p.material];
  throw std::runtime_error("no part " + std::to_string(pid));
}

TEST(CmmQlvMuscle, RelaxedUniaxialStressWithinOnePercentOfOgden) {
  const fs::path cases = fs::path(NECKDYN_SOURCE_DIR) / "cases";
  const Model og = read_deck((cases / "frontal_15g_cmm_active.k").string());
  const Model qv = read_deck((cases / "frontal_15g_cmm_active_qlv.k").string());
  int checked = 0;
  for (const Part& part : og.parts) {
    const auto* o = std::get_if<MatOgden>(&og.materials[part.material].data);
    if (!o) continue;
    const auto* q = std::get_if<MatQlv>(&material_of_part(qv, part.id).data);
    ASSERT_NE(q, nullptr) << "part " << part.id << " is not *MAT_QUASILINEAR_VISCOELASTIC in the QLV deck";
    EXPECT_EQ(q->form, 1);
    const double G0 = o->shear_modulus();
    auto p = [&](double e) {
      double s = 0, en = 1;
      for (int n = 0; n < 6; ++n) s += q->c[n] * (en *= e);
      return s;
    };
    for (int i = 0; i <= 85; ++i) {
      const double l = 0.75 + 0.01 * i, lt = 1.0 / std::sqrt(l);
      double ogden = 0;
      for (int j = 0; j < o->nterms; ++j) ogden += o->mu[j] * (std::pow(l, o->alpha[j]) - std::pow(lt, o->alpha[j]));
      const double qlv = l * l * p(0.5 * (l * l - 1)) - lt * lt * p(0.5 * (lt * lt - 1));
      // Relative, with a floor of 2 % of 2 G0 where the stress passes through zero.
      EXPECT_LE(std::abs(qlv - ogden), 0.01 * std::max(std::abs(ogden), 0.04 * G0)) << "part " << part.id << ", stretch " << l;
    }
    double prony = 0, gsum = 0;
    for (int k = 0; k < o->nprony; ++k) prony += o->gi[k];
    for (int k = 0; k < q->nterms; ++k) gsum += q->g[k];
    EXPECT_NEAR((1.0 + gsum) * q->c[0] / 2.0, G0 + prony, 1e-6 * (G0 + prony)) << "part " << part.id;
    EXPECT_NEAR(q->K, o->bulk_modulus(), 1e-6 * o->bulk_modulus());
    EXPECT_DOUBLE_EQ(q->rho, o->rho);
    ++checked;
  }
  EXPECT_EQ(checked, 44);  // the CMM's 44 muscle parts
}

}  // namespace
