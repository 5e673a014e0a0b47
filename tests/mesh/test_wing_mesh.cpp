#define BOOST_TEST_MODULE wing_mesh
#include <boost/test/unit_test.hpp>

// The C-H wing mesh generator (mesh/WingMeshGenerator.hpp) and the node distributions it uses: the
// planform, the sections on the wall, the collapsed sections beyond the tip, the fixed outer
// boundary, positive volumes, mirror symmetry for a symmetric section, nesting under coarsening,
// and the boundary layout recognised from the nodes alone (wall, tip cut, symmetry root, far field).

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "analysis/Setup.hpp"
#include "flow/Boundary.hpp"
#include "mesh/Airfoil.hpp"
#include "mesh/Metrics.hpp"
#include "mesh/Stretching.hpp"
#include "mesh/WingMeshGenerator.hpp"
#include "SmallWing.hpp"

using namespace aeromol;
using flow::BoundaryKind;

namespace {

const mesh::Airfoil& section() { return testing::agardSection(); }

// A small wing mesh: 49 x 13 x 17 with the tip at plane 8 and the trailing edge at i = 8, nested
// by 2 and 4.
mesh::CHMeshSpec smallSpec() {
  auto s = testing::smallWingSpec(49, 33, 13, 17, 8, 8.0, 0.2, 0.08);
  s.section.smoothing_iterations = 60;
  return s;
}

const mesh::StructuredBlock& smallWing() {
  static const mesh::StructuredBlock b = testing::smallWing(smallSpec());
  return b;
}

double distance(const mesh::Vec3& a, const mesh::Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

}  // namespace

BOOST_AUTO_TEST_CASE(distributions_hit_their_ends_and_steps) {
  const auto g = mesh::geometricDistribution(0.01, 12, 5.0);
  BOOST_TEST(g.front() == 0.0);
  BOOST_TEST(g.back() == 5.0);
  BOOST_TEST(std::fabs(g[1] - 0.01) < 1e-9);
  for (std::size_t m = 2; m < g.size(); ++m)  // constant ratio
    BOOST_TEST(std::fabs((g[m] - g[m - 1]) / (g[m - 1] - g[m - 2]) - (g[2] - g[1]) / g[1]) < 1e-9);
  // Two-sided: clustered ends (sinh branch) and coarse ends (sine branch).
  for (auto [h0, h1] : {std::pair{0.01, 0.05}, std::pair{0.05, 0.01}, std::pair{0.15, 0.12}}) {
    const auto z = mesh::twoSidedDistribution(h0, h1, 16, 1.0);
    BOOST_TEST_CONTEXT("h0 " << h0 << " h1 " << h1) {
      BOOST_TEST(z.front() == 0.0);
      BOOST_TEST(z.back() == 1.0);
      for (std::size_t m = 1; m < z.size(); ++m) BOOST_TEST(z[m] > z[m - 1]);
      BOOST_TEST(std::fabs((z[1] - z[0]) / h0 - 1.0) < 1e-10);
      BOOST_TEST(std::fabs((z[16] - z[15]) / h1 - 1.0) < 1e-10);
    }
  }
  BOOST_CHECK_THROW(mesh::geometricDistribution(0.5, 10, 1.0), std::runtime_error);
  // The default wing's stations: steps 0.04 at the root, 0.015 at the tip, neighbouring steps
  // within 25 % of each other on the wing.
  const mesh::CHMeshSpec spec;
  const auto z = mesh::spanStations(mesh::WingPlanform{}, spec);
  BOOST_TEST(z.size() == 41u);
  for (int m = 2; m <= spec.tip_plane; ++m) {
    const double r = (z[m] - z[m - 1]) / (z[m - 1] - z[m - 2]);
    BOOST_TEST(std::max(r, 1.0 / r) < 1.25);
  }
  BOOST_TEST(std::fabs(z[1] - 0.04) < 1e-12);
  BOOST_TEST(std::fabs(z[spec.tip_plane] - z[spec.tip_plane - 1] - 0.015) < 1e-12);
  BOOST_TEST(std::fabs(z[spec.tip_plane + 1] - z[spec.tip_plane] - 0.015) < 1e-12);
}

BOOST_AUTO_TEST_CASE(planform_of_the_agard_wing) {
  const mesh::WingPlanform p;
  BOOST_TEST(std::fabs(p.semispan - 1.36388) < 1e-5);
  BOOST_TEST(p.chord(0.0) == 1.0);
  BOOST_TEST(std::fabs(p.chord(p.semispan) - 0.65903) < 1e-5);
  // The quarter-chord line is swept 45 degrees; the leading edge more (AGARD 445.6: 46.7 degrees
  // for these chords).
  const double qc_root = p.leadingEdge(0.0) + 0.25, qc_tip = p.leadingEdge(p.semispan) + 0.25 * p.taper;
  BOOST_TEST(std::fabs((qc_tip - qc_root) / p.semispan - 1.0) < 1e-12);
  const double le_sweep = std::atan((p.leadingEdge(p.semispan) - p.leadingEdge(0.0)) / p.semispan) * 180.0 / M_PI;
  BOOST_TEST(std::fabs(le_sweep - 46.74) < 0.01);
  BOOST_TEST(p.leadingEdge(0.0) == 0.0);
  BOOST_TEST(p.chord(2.0 * p.semispan) == p.chord(p.semispan));
}

BOOST_AUTO_TEST_CASE(sections_lie_on_the_wing_and_collapse_beyond_the_tip) {
  const auto& b = smallWing();
  const auto spec = smallSpec();
  const mesh::WingPlanform p;
  BOOST_REQUIRE(b.ni() == 49 && b.nj() == 13 && b.nk() == 17);
  const auto z = mesh::spanStations(p, spec);
  BOOST_TEST(z[0] == 0.0);
  BOOST_TEST(z[spec.tip_plane] == p.semispan);
  BOOST_TEST(std::fabs(z.back() - (p.semispan + spec.section.far_field)) < 1e-12);
  const int te = (spec.section.ni - spec.section.airfoil_points) / 2, ni = b.ni(), le = (ni - 1) / 2;
  for (int k = 0; k < b.nk(); ++k) {
    for (int j = 0; j < b.nj(); ++j)
      for (int i = 0; i < ni; ++i) BOOST_TEST(b.at(i, j, k)[2] == z[k]);  // planes of constant z
    const double c = p.chord(z[k]), xle = p.leadingEdge(z[k]);
    BOOST_TEST_CONTEXT("plane " << k) {
      if (k <= spec.tip_plane) {
        BOOST_TEST(std::fabs(b.at(le, 0, k)[0] - xle) < 1e-12);
        BOOST_TEST(std::fabs(b.at(te, 0, k)[0] - (xle + c)) < 1e-12);
      }
      double off = 0.0, open = 0.0;
      for (int i = te; i <= ni - 1 - te; ++i) {
        const auto& x = b.at(i, 0, k);
        const double xc = (x[0] - xle) / c;
        const double y = k <= spec.tip_plane ? c * (i < le ? section().lower(xc) : section().upper(xc)) : 0.0;
        off = std::max(off, std::fabs(x[1] - y));
        open = std::max(open, distance(x, b.at(ni - 1 - i, 0, k)));
      }
      BOOST_TEST(off < 1e-12);  // the wall nodes on the local section (on the chord line beyond the tip)
      if (k > spec.tip_plane) BOOST_TEST(open == 0.0);  // collapsed: upper and lower nodes coincide
      if (k <= spec.tip_plane) BOOST_TEST(open > 0.001 * c);
    }
  }
}

BOOST_AUTO_TEST_CASE(collapsed_sections_continue_the_planform_without_a_kink) {
  // Leading and trailing edge lines: the slope just beyond the tip is the wing's (within the
  // first-order difference of the two steps), and they level off further out.
  const auto& b = smallWing();
  const int tip = smallSpec().tip_plane, le = (b.ni() - 1) / 2, te = 8;
  for (int i : {le, te}) {
    auto slope = [&](int k) { return (b.at(i, 0, k + 1)[0] - b.at(i, 0, k)[0]) / (b.at(i, 0, k + 1)[2] - b.at(i, 0, k)[2]); };
    BOOST_TEST_CONTEXT("node line i = " << i) {
      BOOST_TEST(std::fabs(slope(tip) - slope(tip - 1)) < 0.1 * std::fabs(slope(tip - 1)));
      BOOST_TEST(std::fabs(slope(b.nk() - 2)) < 0.01 * std::fabs(slope(tip - 1)));
    }
  }
}

BOOST_AUTO_TEST_CASE(outer_boundary_is_the_same_in_every_plane_and_volumes_are_positive) {
  const auto& b = smallWing();
  double moved = 0.0;
  for (int k = 1; k < b.nk(); ++k) {
    for (int i = 0; i < b.ni(); ++i)
      moved = std::max(moved, std::hypot(b.at(i, b.nj() - 1, k)[0] - b.at(i, b.nj() - 1, 0)[0],
                                         b.at(i, b.nj() - 1, k)[1] - b.at(i, b.nj() - 1, 0)[1]));
    for (int j = 0; j < b.nj(); ++j)  // the outflow faces too
      for (int i : {0, b.ni() - 1})
        moved = std::max(moved, std::hypot(b.at(i, j, k)[0] - b.at(i, j, 0)[0], b.at(i, j, k)[1] - b.at(i, j, 0)[1]));
  }
  BOOST_TEST(moved < 1e-12);
  const auto m = mesh::computeMetrics(b);
  BOOST_TEST(*std::min_element(m.volume.begin(), m.volume.end()) > 0.0);
}

BOOST_AUTO_TEST_CASE(symmetric_section_gives_a_mirror_symmetric_mesh) {
  const auto& b = smallWing();
  double err = 0.0;
  for (int k = 0; k < b.nk(); ++k)
    for (int j = 0; j < b.nj(); ++j)
      for (int i = 0; i < b.ni(); ++i) {
        const auto& x = b.at(i, j, k);
        const auto& y = b.at(b.ni() - 1 - i, j, k);
        err = std::max({err, std::fabs(x[0] - y[0]), std::fabs(x[1] + y[1]), std::fabs(x[2] - y[2])});
      }
  BOOST_TEST(err <= 1e-12);  // as the 2-D C-mesh (test_mesh_generator)
}

BOOST_AUTO_TEST_CASE(layout_names_wall_tip_cut_symmetry_and_far_field) {
  const auto spec = smallSpec();
  for (int n : {1, 2, 4}) {
    const auto b = analysis::coarsen(smallWing(), n, "small wing");
    const auto L = flow::detectCMesh(b, "small wing");
    const int te = 8 / n, tip = spec.tip_plane / n, nci = b.ni() - 1, ncj = b.nj() - 1, nck = b.nk() - 1;
    BOOST_TEST_CONTEXT("coarsened by " << n) {
      BOOST_TEST(L.te_lower_node == te);
      // The wall: the wing's layers plus the one that closes the tip.
      int walls = 0;
      bool tip_cut = false, root_symmetry = false, far_end = false;
      for (const auto& s : L.segments) {
        if (s.kind == BoundaryKind::Wall) {
          ++walls;
          BOOST_TEST(s.dir == 1);
          BOOST_TEST(s.lo[0] == te);
          BOOST_TEST(s.hi[0] == nci - te);
          BOOST_TEST(s.lo[2] == 0);
          BOOST_TEST(s.hi[2] == tip + 1);
        }
        if (s.kind == BoundaryKind::CMeshCut && s.lo[0] == 0 && s.hi[0] == nci)
          tip_cut = s.lo[2] == tip + 1 && s.hi[2] == nck;
        if (s.dir == 2 && s.side == 0) root_symmetry = s.kind == BoundaryKind::Symmetry && s.hi[1] == ncj;
        if (s.dir == 2 && s.side == 1) far_end = s.kind == BoundaryKind::FarField;
      }
      BOOST_TEST(walls == 1);
      BOOST_TEST(tip_cut);
      BOOST_TEST(root_symmetry);
      BOOST_TEST(far_end);
      BOOST_TEST(analysis::isWingLayout(L));
    }
  }
}

BOOST_AUTO_TEST_CASE(a_wall_after_collapsed_sections_is_refused) {
  // Reopen the section of the last plane: the wall would reappear beyond the tip.
  mesh::StructuredBlock b = smallWing();
  const int k = b.nk() - 1, ni = b.ni();
  for (int i = 10; i < ni - 10; ++i) b.at(i, 0, k)[1] += (i < (ni - 1) / 2 ? -1e-3 : 1e-3);
  try {
    flow::detectCMesh(b, "edited wing");
    BOOST_FAIL("accepted");
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    BOOST_TEST(msg.find("edited wing") != std::string::npos);
    BOOST_TEST(msg.find("k = 15") != std::string::npos);
  }
}

BOOST_AUTO_TEST_CASE(bad_planform_and_spans_are_reported) {
  mesh::WingPlanform p;
  p.taper = 0.0;
  BOOST_CHECK_THROW(mesh::generateCHMesh(section(), p, smallSpec()), std::runtime_error);
  auto s = smallSpec();
  s.tip_plane = s.nk - 2;
  BOOST_CHECK_THROW(mesh::generateCHMesh(section(), mesh::WingPlanform{}, s), std::runtime_error);
}

BOOST_AUTO_TEST_CASE(force_reference_area_is_the_planform) {
  analysis::MeshSetup m;
  m.block = smallWing();
  m.metrics = mesh::computeMetrics(m.block);
  m.layout = flow::detectCMesh(m.block, "small wing");
  const mesh::WingPlanform p;
  BOOST_TEST(std::fabs(analysis::forceReferenceArea(m) - p.area()) < 1e-12);
  BOOST_TEST(std::fabs(p.area() - 0.5 * (0.762 / 0.5587) * (1.0 + 0.3682 / 0.5587)) < 1e-15);
}
