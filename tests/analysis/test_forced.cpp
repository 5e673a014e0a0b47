#define BOOST_TEST_MODULE forced
#include <boost/test/unit_test.hpp>

// Forced harmonic plunge of a NACA 0012 on a coarse C-mesh at M 0.5 (subsonic: close to linear
// theory), rigid and deforming mesh: cycle-to-cycle convergence of the first-harmonic lift, the
// sign and size of A_11 against quasi-steady theory, and agreement of the two mesh movements.
#include "CoarseCase.hpp"
#include "analysis/ForcedMotion.hpp"
#include "analysis/Setup.hpp"
#include "analysis/SteadySolver.hpp"
#include "mesh/CMeshGenerator.hpp"

#include <cmath>
#include <memory>

using namespace aeromol;
using aeromol::testing::CoarseCase;

BOOST_FIXTURE_TEST_CASE(harmonic_plunge_on_rigid_and_deforming_meshes, CoarseCase) {
  const auto& r2 = *r2_;
  const auto& r1 = *r1_;

  analysis::HarmonicOptions o;
  o.amplitude = 0.01;
  o.reduced_frequency = 0.5;
  o.steps_per_cycle = 24;
  o.max_cycles = 6;
  o.tolerance = 0.005;
  std::complex<double> a11[2];
  for (int m = 0; m < 2; ++m) {
    const auto movement = m == 0 ? analysis::MeshMovement::Rigid : analysis::MeshMovement::Deforming;
    const auto shape =
        analysis::modeShape(block, layout, analysis::RigidMode::Plunge, movement, motion::SpringOptions{});
    const auto r = analysis::runHarmonic(r2, r1, block, shape, analysis::RigidMode::Plunge, steady.state, o);
    BOOST_TEST_MESSAGE(analysis::toString(movement)
                       << ": A11 = " << r.lift << ", A21 = " << r.moment << " after " << r.cycles << " cycles (change "
                       << r.last_change << "), " << r.wall_seconds << " s");
    BOOST_TEST(r.converged);
    a11[m] = r.lift;
  }
  // Quasi-steady theory: CL = -CL_alpha h'/U, i.e. Im A11 = -2k CL_alpha; with the circulation lag
  // (Theodorsen |C(0.5)| ~ 0.6) and this coarse mesh the magnitude lies well inside [0.2, 1.2] of it.
  const double cla = 2.0 * M_PI / std::sqrt(1.0 - fs.mach * fs.mach);
  const double quasi = 2.0 * o.reduced_frequency * cla;
  BOOST_TEST(a11[0].imag() < 0.0);
  BOOST_TEST(std::abs(a11[0]) > 0.2 * quasi);
  BOOST_TEST(std::abs(a11[0]) < 1.2 * quasi);
  // Rigid and deforming mesh describe the same motion of the body.
  BOOST_TEST(std::abs(a11[0] - a11[1]) / std::abs(a11[0]) < 0.02);
}

// Pulse transfer function vs harmonic oscillation (paper Fig. 4: "agree well"), pitch at k = 0.5.
BOOST_FIXTURE_TEST_CASE(pulse_and_harmonic_pitch_agree, CoarseCase) {
  const auto& r2 = *r2_;
  const auto& r1 = *r1_;
  const double amp = 0.1 * M_PI / 180.0;
  const auto shape = analysis::modeShape(block, layout, analysis::RigidMode::Pitch, analysis::MeshMovement::Deforming,
                                         motion::SpringOptions{});
  analysis::HarmonicOptions ho;
  ho.amplitude = amp;
  ho.reduced_frequency = 0.5;
  ho.steps_per_cycle = 32;
  const auto h = analysis::runHarmonic(r2, r1, block, shape, analysis::RigidMode::Pitch, steady.state, ho);
  analysis::PulseOptions po;
  po.amplitude = amp;
  po.dt = 0.1;
  po.duration = 40.0;
  const auto p = analysis::runPulse(r2, r1, block, shape, analysis::RigidMode::Pitch, steady.state, po);
  const auto [pl, pm] = p.at(0.5, fs.mach);
  BOOST_TEST_MESSAGE("harmonic A12 = " << h.lift << ", A22 = " << h.moment << "; pulse A12 = " << pl << ", A22 = " << pm
                                       << "; final force ratio " << p.final_force_ratio);
  BOOST_TEST(h.converged);
  BOOST_TEST(p.final_force_ratio < 0.01);  // the response has decayed
  const double scale = std::abs(h.lift);
  BOOST_TEST(std::abs(h.lift - pl) / scale < 0.02);
  BOOST_TEST(std::abs(h.moment - pm) / scale < 0.02);
}
